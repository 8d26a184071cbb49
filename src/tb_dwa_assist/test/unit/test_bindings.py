"""The Python view of tb_dwa_core: the arbiter's policy in-process, and bad arguments as ValueErrors."""

import math

import numpy as np
import pytest
import yaml

import tb_dwa_assist as dwa
from tb_common.paths import share


def wall_scan(d: float, beams: int = 360) -> np.ndarray:
    """`beams` beams over the circle, a straight wall `d` metres ahead of the LiDAR."""
    a = np.arange(beams) * 2 * math.pi / beams
    c = np.cos(a)
    return np.where(c > 0.05, np.minimum(3.5, d / np.maximum(c, 1e-9)), 3.5).astype(np.float32)


def walled_map() -> np.ndarray:
    grid = np.zeros((40, 60), dtype=np.int8)
    grid[:, 30] = 100  # a wall across the whole map at x = 1.5 m (0.05 m cells from the origin)
    return grid


LAYOUT = {"angle_min": 0.0, "angle_increment": 2 * math.pi / 360, "range_min": 0.12, "range_max": 3.5}


def test_params_from_the_shipped_yaml():
    data = yaml.safe_load(share("tb_dwa_assist", "config", "dwa.yaml").read_text())
    p = dwa.ArbiterParams.from_dict(data)
    assert p.takeover_distance == data["takeover_distance"]
    assert p.unknown_cells == data["unknown_cells"]
    assert "planner/max_v" in dwa.param_names()


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ({"takover_distance": 0.17}, "unknown parameter 'takover_distance'"),
        ({"planner": {"max_v": -1.0}}, "parameter 'planner/max_v': expected a number > 0, got -1"),
        ({"c2": "two"}, "got 'two'"),
        ({"v_samples": [1, 2]}, "parameter 'v_samples'"),
    ],
)
def test_bad_params_are_value_errors_naming_the_key(data, words):
    with pytest.raises(ValueError, match=words.replace("(", r"\(").replace(")", r"\)")):
        dwa.ArbiterParams.from_dict(data)


def test_takeover_counts_runs_and_hands_back_with_hysteresis():
    t = dwa.Takeover(0.17)
    assert t.release_distance == pytest.approx(0.17 + dwa.ArbiterParams().release_margin)
    assert t.update(0.3) == (False, False)
    assert t.update(0.16) == (True, True)
    assert t.update(0.15) == (True, False)
    assert t.update(0.2) == (True, False)  # above 0.17, within the release distance
    for _ in range(dwa.ArbiterParams().release_scans - 1):
        assert t.update(0.25) == (True, False)
    assert t.update(0.25) == (False, False)
    assert t.takeovers == 1


def test_takeover_from_params():
    p = dwa.ArbiterParams.from_dict({"takeover_distance": 0.2, "release_margin": 0.1, "release_scans": 1})
    t = dwa.Takeover.from_params(p)
    assert (t.distance, t.release_distance) == pytest.approx((0.2, 0.3))
    assert t.update(0.2) == (True, True)
    assert t.update(0.31) == (False, False)
    with pytest.raises(ValueError, match="parameter 'release_scans': expected an integer >= 1, got 0"):
        dwa.ArbiterParams.from_dict({"release_scans": 0})
    with pytest.raises(ValueError, match="distance: expected a number >= 0"):
        dwa.Takeover(-1.0)


def test_the_controller_in_process_matches_its_gtest_cases():
    c = dwa.AssistController(dwa.ArbiterParams())
    out = c.command((0.0, 0.0, 0.0), (0.0, 0.0), wall_scan(0.12), now=0.0, target=(2.0, 0.0), **LAYOUT)
    assert out["mode"] == "recovery" and out["v"] < 0.0  # inside the LiDAR's clearance: back out
    out = c.command((0.0, 0.0, 0.0), (0.0, 0.0), wall_scan(3.4), now=0.0, target=(1.0, 0.0), **LAYOUT)
    assert out["mode"] == "plan" and out["v"] > 0.0 and out["best"] >= 0
    v, w, admissible, heading, clearance, velocity, score = out["arcs"][out["best"]]
    assert admissible and 0.0 <= heading <= 1.0 and score > 0.0
    assert dwa.closest_return(wall_scan(0.5), 0.12, 3.5) == pytest.approx(0.5, abs=1e-6)


def test_a_map_gives_global_paths():
    c = dwa.AssistController(dwa.ArbiterParams())
    c.set_map(walled_map(), 0.05, (0.0, 0.0))
    assert c.has_map
    assert c.reachable((0.5, 1.0), (1.0, 1.0))
    assert not c.reachable((0.5, 1.0), (2.5, 1.0))


def test_drive_home_outcomes():
    c = dwa.AssistController(dwa.ArbiterParams())
    c.set_map(walled_map(), 0.05, (0.0, 0.0))
    home = dwa.DriveHome((0.5, 1.0), dwa.ArbiterParams(), tolerance=0.1, timeout=120.0)
    assert home.judge((1.0, 1.0, 0.0), 3.0, c) == "" and home.remaining == pytest.approx(0.5)
    assert home.judge((0.55, 1.0, 0.0), 3.0, c) == "reached"
    assert home.judge((1.0, 1.0, 0.0), 121.0, c) == "timeout"
    assert home.judge((2.5, 1.0, 0.0), 3.0, c) == "no_path"  # beyond the wall
    assert home.judge((1.0, 1.0, 0.0), 3.0, c, fresh=False, elapsed_wall=11.0) == "no_sensors"
    with pytest.raises(ValueError, match="pose"):
        home.judge((math.nan, 1.0, 0.0), 3.0, c)
    defaults = dwa.DriveHome((0.5, 1.0), dwa.ArbiterParams())  # the parameters' tolerance and timeout
    assert defaults.judge((1.0, 1.0, 0.0), dwa.ArbiterParams().home_timeout - 1.0, c) == ""
    assert defaults.judge((1.0, 1.0, 0.0), dwa.ArbiterParams().home_timeout + 1.0, c) == "timeout"


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"pose": (math.nan, 0.0, 0.0)}, "pose: expected a finite"),
        ({"ranges": np.zeros((2, 360), dtype=np.float32)}, "ranges: expected a non-empty 1-D array"),
        ({"ranges": np.zeros(0, dtype=np.float32)}, "ranges: expected a non-empty 1-D array"),
        ({"angle_increment": math.inf}, "angle_increment: expected a finite number"),
        ({"angle_increment": 0.0}, "angle_increment: expected a non-zero number"),
        ({"target": (0.0, math.inf)}, "target: expected a finite"),
        ({"current": (math.nan, 0.0)}, "current.v: expected a finite"),
    ],
)
def test_bad_arguments_are_value_errors_naming_the_argument(kwargs, words):
    c = dwa.AssistController(dwa.ArbiterParams())
    args = {"pose": (0.0, 0.0, 0.0), "current": (0.0, 0.0), "ranges": wall_scan(1.0), "now": 0.0,
            "target": (1.0, 0.0), **LAYOUT}  # fmt: skip
    args.update(kwargs)
    with pytest.raises(ValueError, match=words):
        c.command(**args)


def test_a_bad_map_is_a_value_error():
    c = dwa.AssistController(dwa.ArbiterParams())
    with pytest.raises(ValueError, match="data: expected a 2-D"):
        c.set_map(np.zeros(10, dtype=np.int8), 0.05, (0.0, 0.0))
    with pytest.raises(ValueError, match="resolution"):
        c.set_map(np.zeros((4, 4), dtype=np.int8), 0.0, (0.0, 0.0))
    with pytest.raises(ValueError, match="origin: expected a finite"):
        c.set_map(np.zeros((4, 4), dtype=np.int8), 0.05, (math.nan, 0.0))
    assert not c.has_map


def sensing(d: float, **kwargs) -> dict:
    return {"pose": (0.0, 0.0, 0.0), "current": (0.0, 0.0), "ranges": wall_scan(d), "now": 0.0, **LAYOUT, **kwargs}


def test_the_scored_arcs_come_only_when_asked_and_do_not_change_the_decision():
    params = dwa.ArbiterParams.from_dict({"takeover_distance": 1.0})  # the DWA plans in front of a wall 0.6 m off
    plain = dwa.Arbitration(params).decide(dqn=(0.15, 0.0), **sensing(0.6))
    scored = dwa.Arbitration(params).decide(dqn=(0.15, 0.0), arcs=True, **sensing(0.6))
    assert plain["mode"] == "plan" and "arcs" not in plain and plain["best"] >= 0
    assert len(scored["arcs"]) > 100 and scored["arcs"][scored["best"]][:2] == (scored["v"], scored["w"])
    assert {k: v for k, v in scored.items() if k != "arcs"} == plain


def test_arbitration_decides_as_the_node():
    a = dwa.Arbitration(dwa.ArbiterParams())
    clear = a.decide(dqn=(0.15, 0.0), **sensing(0.6))
    assert clear["controller"] == "dqn" and (clear["v"], clear["w"]) == (0.15, 0.0)
    assert clear["closest"] == pytest.approx(0.6)
    taken = a.decide(dqn=(0.15, 0.0), **sensing(0.16))
    assert taken["controller"] in ("dwa", "recovery") and taken["v"] <= 0.0 and "mode" in taken
    assert (a.takeovers, a.dwa_steps, a.dqn_steps, a.dwa_in_charge) == (1, 1, 1, True)
    stop = a.decide(dqn=(0.15, 0.0), stale="no /odom", **sensing(0.6))
    assert (stop["controller"], stop["reason"], stop["v"]) == ("stop", "no /odom", 0.0)
    assert a.decide(dqn=(math.nan, 0.0), **sensing(0.6))["controller"] == "stop"
    assert a.decide(dqn=(0.15, 0.0), **sensing(0.6, pose=None))["controller"] == "stop"
    a.restart()
    assert not a.dwa_in_charge
    a.set_goal((1.0, 2.0))
    assert a.goal == (1.0, 2.0)
    with pytest.raises(ValueError, match="goal: expected a finite"):
        a.set_goal((math.nan, 0.0))


def test_arbitration_drives_home_step_by_step():
    a = dwa.Arbitration(dwa.ArbiterParams())
    a.set_map(walled_map(), 0.05, (0.0, 0.0))
    assert a.has_map
    home = a.start_drive_home((0.5, 1.0))
    outcome, d = a.drive_home_step(home, elapsed=1.0, **sensing(3.4, pose=(1.0, 1.0, math.pi)))
    assert outcome == "" and d["controller"] == "drive_home" and d["reason"] == "drive_home" and d["v"] > 0.0
    outcome, d = a.drive_home_step(home, elapsed=1.2, stale="no /scan", **sensing(3.4, pose=(1.0, 1.0, math.pi)))
    assert outcome == "" and (d["reason"], d["v"], d["w"]) == ("no /scan", 0.0, 0.0)
    outcome, d = a.drive_home_step(home, elapsed=1.4, **sensing(3.4, pose=(2.5, 1.0, math.pi)))
    assert outcome == "no_path" and (d["v"], d["w"]) == (0.0, 0.0)
    # what the action's result reports: the first pose, what drove the last command, the node's log line
    assert home.start == (1.0, 1.0, math.pi) and home.controller == "no /scan"
    assert home.failure_text(outcome).startswith("drive home to (0.50, 1.00) failed (no_path) from (1.00, 1.00, 3.14")
    with pytest.raises(ValueError, match="outcome: expected one of reached, .* got 'lost'"):
        home.failure_text("lost")
    # the carry-over state a checkpoint keeps, and a bad one named
    state = a.state()
    assert set(state) >= {"in_charge", "takeovers", "goal", "dwa_steps", "replan_counter"}
    fresh = dwa.Arbitration(dwa.ArbiterParams())
    fresh.restore(state)
    assert fresh.state() == state
    with pytest.raises(ValueError, match="arbiter state: 'takeovers' must be >= 0, got -2"):
        fresh.restore({**state, "takeovers": -2})
    with pytest.raises(ValueError, match="arbiter state: missing 'goal'"):
        fresh.restore({k: v for k, v in state.items() if k != "goal"})
    outcome, _ = a.drive_home_step(home, elapsed=2.0, **sensing(3.4, pose=(0.55, 1.0, math.pi)))
    assert outcome == "reached"
    with pytest.raises(ValueError, match="elapsed: expected a finite"):
        a.drive_home_step(home, elapsed=math.nan, **sensing(3.4))
    with pytest.raises(ValueError, match="ranges: expected a non-empty 1-D array"):
        a.decide(dqn=(0.0, 0.0), **{**sensing(3.4), "ranges": np.zeros((2, 3), dtype=np.float32)})


def test_the_arbiter_takes_lds02_scans_whose_beam_count_changes_every_scan():
    a = dwa.Arbitration(dwa.ArbiterParams())
    for i, n in enumerate((231, 259, 244, 237)):
        ranges = wall_scan(0.16, beams=n)
        d = a.decide(
            pose=(0.0, 0.0, 0.0), current=(0.0, 0.0), ranges=ranges, angle_min=0.0, angle_increment=2 * math.pi / n,
            range_min=0.12, range_max=3.5, now=0.2 * i, dqn=(0.15, 0.0),
        )  # fmt: skip
        assert d["closest"] == pytest.approx(0.16, abs=1e-6)
        assert d["controller"] in ("dwa", "recovery") and d["v"] <= 0.0  # never on into the wall
    assert a.takeovers == 1 and a.dwa_steps == 4
