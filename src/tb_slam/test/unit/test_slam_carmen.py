import os
from pathlib import Path

import numpy as np
import pytest

from tb_slam.carmen import CarmenError, read_carmen
from tb_slam.metrics import load_relations

DATA = Path(os.environ.get("TB_DATASETS", Path(__file__).resolve().parents[5] / "shared" / "datasets")) / "mit-csail"


def _line(n, ranges, pose, stamp):
    return f"FLASER {n} {' '.join(map(str, ranges))} {pose} {pose} {stamp} host 0.0"


def test_flaser_lines(tmp_path):
    path = tmp_path / "log.clf"
    path.write_text(
        "# comment\nPARAM robot_x 0\n"
        + _line(3, [1.0, 2.0, 81.91], "1 2 0.5", 100.25)
        + "\n"
        + _line(3, [1.5, 2.5, 3.0], "1.1 2 0.5", 100.5)
        + "\n"
    )
    log = read_carmen(path)
    assert log.ranges.shape == (2, 3) and log.ranges[0, 2] == 81.91
    np.testing.assert_allclose(log.odometry[1], [1.1, 2.0, 0.5])
    np.testing.assert_allclose(log.timestamps, [100.25, 100.5])
    assert np.isclose(log.angle_min, -np.pi / 2) and np.isclose(log.angle_increment, np.pi / 2)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        ("FLASER 3 1 2\n", "clf:1: malformed"),
        (_line(3, [1, 2, 3], "0 0 0", 1.0) + "\n" + _line(2, [1, 2], "0 0 0", 2.0) + "\n", "clf:2: 2 ranges"),
        ("# only comments\n", "no FLASER"),
        ("FLASER x\n", "malformed"),
    ],
)
def test_bad_logs_name_file_and_line(tmp_path, text, match):
    path = tmp_path / "bad.clf"
    path.write_text(text)
    with pytest.raises(CarmenError, match=match):
        read_carmen(path)


@pytest.mark.skipif(not DATA.is_dir(), reason="the MIT CSAIL dataset is not on this machine")
def test_mit_csail_log_and_relations():
    log = read_carmen(DATA / "mit-csail.clf")
    assert log.ranges.shape == (1988, 361)
    np.testing.assert_allclose(log.odometry[0], [576.536523, 0.106594, -2.255213])
    relations = load_relations(str(DATA / "mit-csail.relations"))
    assert relations.shape == (1172, 5)
    # every relation's timestamps are scans of the log
    stamps = relations[:, :2].ravel()
    gaps = np.abs(log.timestamps[None, :] - stamps[:, None]).min(axis=1)
    assert gaps.max() < 1e-4
