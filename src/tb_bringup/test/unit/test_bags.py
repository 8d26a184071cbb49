import shutil
import subprocess

import pytest
from bringup_helpers import episode_rows as _rows
from rosbags.rosbag1 import Writer
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from tb_bringup import analyze
from tb_bringup.bags import BagError, bag_parts, read_episodes, write_episodes
from tb_common.paths import share
from tb_dql_agent.metrics import FIELDS, OPTIONAL_FIELDS


def test_episodes_round_trip_through_a_bag(tmp_path):
    rows = _rows()
    bag = write_episodes(tmp_path / "run.bag", rows)
    got, report = read_episodes(bag, FIELDS)
    assert got == rows and report.warnings == [] and report.messages == len(rows)


@pytest.mark.skipif(shutil.which("rosbag") is None, reason="needs ROS's rosbag command")
def test_rosbag_info_reads_our_bags(tmp_path):
    bag = write_episodes(tmp_path / "run.bag", _rows())
    info = subprocess.run(["rosbag", "info", str(bag)], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0, info.stderr
    assert "/dql/episode_metrics" in info.stdout and "tb_msgs/EpisodeMetrics" in info.stdout and "6 msgs" in info.stdout


def test_a_truncated_bag_gives_a_warning_and_the_episodes_before_the_cut(tmp_path):
    rows = _rows(40)
    bag = write_episodes(tmp_path / "run.bag", rows)
    data = bag.read_bytes()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    got, report = read_episodes(cut, FIELDS)
    assert report.warnings and "not a complete bag" in report.warnings[0]
    assert 0 < len(got) < len(rows) and got == rows[: len(got)]


def test_a_cut_lz4_bag_gives_the_episodes_of_its_whole_chunks(tmp_path):
    rows = _rows(40)
    bag = write_episodes(tmp_path / "run.bag", rows, lz4=True, chunk=1024)
    assert read_episodes(bag, FIELDS)[0] == rows
    data = bag.read_bytes()
    cut = tmp_path / "cut.bag"
    cut.write_bytes(data[: int(len(data) * 0.6)])
    got, report = read_episodes(cut, FIELDS)
    assert report.warnings and 0 < len(got) < len(rows) and got == rows[: len(got)]


def test_a_split_bag_reads_as_one_under_its_name(tmp_path):
    rows = _rows(12)
    for i, part in enumerate((rows[:5], rows[5:9], rows[9:])):
        write_episodes(tmp_path / f"run_{i}.bag", part, stamps_ns=[(r["episode"]) * 10**9 for r in part])
    write_episodes(tmp_path / "run_10.bag", [], stamps_ns=[])  # no episode ended while it was recorded
    (tmp_path / "other_0.bag").write_bytes(b"")  # another recording beside it
    got, report = read_episodes(tmp_path / "run.bag", FIELDS)
    assert got == rows and report.messages == 12
    with pytest.raises(BagError, match="no such bag"):
        read_episodes(tmp_path / "none.bag", FIELDS)


def test_a_bag_still_recording_is_its_active_file(tmp_path):
    # `rosbag record -O run.bag` writes run.bag.active until it closes; before its first close there is no run.bag
    assert bag_parts(tmp_path / "run.bag") == []
    write_episodes(tmp_path / "run.bag.active", _rows(2), stamps_ns=[10**9, 2 * 10**9])
    assert bag_parts(tmp_path / "run.bag") == [tmp_path / "run.bag.active"]
    got, _ = read_episodes(tmp_path / "run.bag", FIELDS)
    assert got == _rows(2)
    (tmp_path / "run.bag.active").rename(tmp_path / "run.bag")
    assert bag_parts(tmp_path / "run.bag") == [tmp_path / "run.bag"]


def test_a_bag_without_the_topic_names_what_it_has(tmp_path):
    store = get_typestore(Stores.ROS1_NOETIC)
    path = tmp_path / "other.bag"
    with Writer(path) as w:
        c = w.add_connection("/chatter", "std_msgs/msg/String", typestore=store)
        w.write(c, 1, store.serialize_ros1(store.types["std_msgs/msg/String"](data="hi"), "std_msgs/msg/String"))
    with pytest.raises(BagError, match=r"no topic /dql/episode_metrics; the bag has \['/chatter'\]"):
        read_episodes(path, FIELDS)


def test_another_robots_message_definition_names_the_missing_fields(tmp_path):
    store = get_typestore(Stores.ROS1_NOETIC)
    definition = "uint32 episode\nfloat64 epsilon\nstring method\n"
    store.register(get_types_from_msg(definition, "tb_msgs/msg/EpisodeMetrics"))
    cls = store.types["tb_msgs/msg/EpisodeMetrics"]
    path = tmp_path / "foreign.bag"
    with Writer(path) as w:
        c = w.add_connection("/dql/episode_metrics", "tb_msgs/msg/EpisodeMetrics", typestore=store)
        w.write(c, 1, store.serialize_ros1(cls(episode=1, epsilon=0.5, method="x"), "tb_msgs/msg/EpisodeMetrics"))
    with pytest.raises(BagError, match=r"lacks field\(s\) \['steps', 'goals'"):
        read_episodes(path, FIELDS)


def write_older_bag(path, rows, dropped):
    """A bag recorded with an EpisodeMetrics definition that did not yet have the field `dropped`."""
    store = get_typestore(Stores.ROS1_NOETIC)
    lines = share("tb_msgs", "msg", "EpisodeMetrics.msg").read_text().splitlines()
    definition = "\n".join(line for line in lines if not line.startswith(f"uint32 {dropped} ")) + "\n"
    assert definition.count("\n") == len(lines) - 1  # exactly one field is gone
    store.register(get_types_from_msg(definition, "tb_msgs/msg/EpisodeMetrics"))
    cls = store.types["tb_msgs/msg/EpisodeMetrics"]
    header = store.types["std_msgs/msg/Header"]
    stamp = store.types["builtin_interfaces/msg/Time"]
    with Writer(path) as w:
        c = w.add_connection("/dql/episode_metrics", "tb_msgs/msg/EpisodeMetrics", typestore=store)
        for k, row in enumerate(rows):
            values = {f: row[f] for f in FIELDS if f != dropped}
            msg = cls(header=header(seq=k, stamp=stamp(sec=k + 1, nanosec=0), frame_id=""), **values)
            w.write(c, (k + 1) * 10**9, store.serialize_ros1(msg, "tb_msgs/msg/EpisodeMetrics"))
    return path


def test_a_bag_recorded_before_assisted_goals_reads_it_as_zero(tmp_path):
    rows = _rows(3, assisted=2)
    bag = write_older_bag(tmp_path / "old.bag", rows, "assisted_goals")
    with pytest.raises(BagError, match=r"lacks field\(s\) \['assisted_goals'\]"):
        read_episodes(bag, FIELDS)  # no default given: the field is required
    got, report = read_episodes(bag, FIELDS, defaults=OPTIONAL_FIELDS)
    assert got == [r | {"assisted_goals": 0} for r in rows]
    assert len(report.warnings) == 1 and "has no field(s) ['assisted_goals']" in report.warnings[0]
    assert analyze.main([str(bag), "-o", str(tmp_path / "out")]) == 0
    table = (tmp_path / "out" / "00_old_episodes.csv").read_text().splitlines()
    column = table[0].split(",").index("assisted_goals")
    assert {line.split(",")[column] for line in table[1:]} == {"0"}


def test_analysis_of_bags_and_csvs_gives_the_same_tables(tmp_path, capsys):
    plain, assisted = _rows(8), _rows(8, assisted=5)
    bag = write_episodes(tmp_path / "plain.bag", plain)
    bag2 = write_episodes(tmp_path / "assisted.bag", assisted)
    csv_dir = tmp_path / "csv"
    analyze.write_rows(plain, csv_dir / "metrics.csv")
    out = tmp_path / "out"
    code = analyze.main([str(bag), str(csv_dir), str(bag2), str(tmp_path / "missing.bag"), "-o", str(out)])
    assert code == 1  # one input failed, the others were analysed
    err = capsys.readouterr().err
    assert "missing.bag: no such bag" in err and "Traceback" not in err
    from_bag = (out / "00_plain_episodes.csv").read_text()
    from_csv = (out / "01_csv_episodes.csv").read_text()
    assert from_bag == from_csv
    assert (out / "fig4.png").stat().st_size > 10_000 and (out / "fig6.png").stat().st_size > 10_000


def test_arms_split_on_dwa_assistance():
    import numpy as np

    cols = {"method": np.array(["dynamic"], dtype=object), "assisted_steps": np.array([0.0, 3.0])}
    assert analyze.arm_of(cols) == "dynamic + DWA"
    cols["assisted_steps"] = np.zeros(2)
    assert analyze.arm_of(cols) == "dynamic"


def test_the_in_process_trainer_writes_a_bag_the_analysis_reads(tmp_path):
    from tb_bringup import train

    out = tmp_path / "run"
    args = ["--episodes", "2", "--out", str(out), "--quiet", "--bag", str(tmp_path / "run.bag")]
    assert train.main([*args, "--seed", "2"]) == 0
    assert analyze.main([str(tmp_path / "run.bag"), "-o", str(tmp_path / "a")]) == 0
    assert (tmp_path / "a" / "00_run_episodes.csv").read_text() == (out / "metrics.csv").read_text()
