"""The Fig. 6 runner on any world (--world, home at its spawn), its step-matched control arm, the paper's literal
hand-back, and the bad input it refuses before any run starts."""

import json
import math

import pytest

from tb_bringup.assist_env import AssistEnv
from tb_bringup.assist_train import AssistRun, build
from tb_bringup.fig6 import HAND_BACK
from tb_bringup.fig6 import main as fig6_main

SHORT = "{task: {max_steps: 25}, learner: {replay_capacity: 5000}}"


def quick(out, *extra: str, map_source: str = "world") -> list[str]:
    args = ["--backend", "inprocess", "--noise", "none", "--seeds", "1", "--episodes", "2", "--eval-episodes", "1"]
    return [*args, "--map-source", map_source, "--jobs", "1", "--out", str(out), "--overrides", SHORT, *extra]


@pytest.mark.parametrize(
    ("extra", "expected"),
    [
        (["--world", "atlantis"], "unknown world 'atlantis'; available worlds: "),
        (["--world", "{bad}"], "field 'bounds': expected"),
        (["--home", "1.0,0.35"], "--home: expected a point where the robot's 0.105 m disc is clear in "),
        (["--home", "one,two"], "--home: expected X,Y in metres, got 'one,two'"),
        (["--world", "house"], "--map-source saved: the mapping tour drives maze_physical only; give --map"),
    ],
)
def test_a_bad_world_or_home_is_one_line_and_exit_2_before_any_run(tmp_path, capsys, extra, expected):
    if "{bad}" in extra:
        bad = tmp_path / "bad.yaml"
        bad.write_text("bounds: [0, 0]\nspawn: [0, 0, 0]\n")
        extra = ["--world", str(bad)]
        expected = f"{bad}: {expected}"
    out = tmp_path / "out"
    map_source = "saved" if "mapping tour" in expected else "world"
    assert fig6_main(quick(out, *extra, map_source=map_source)) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("fig6: ") and expected in err[0], err
    assert not (out / "dql_dwa").exists()


def test_drive_home_goes_to_the_worlds_spawn_by_default():
    trainer = build(
        AssistRun(seed=0, episodes=1, noise="none", world="turtlebot3_world", overrides={"task": {"max_steps": 20}})
    )
    env = trainer.env
    assert isinstance(env, AssistEnv)
    assert env.home.target == (-2.0, -0.5)
    trainer.run_episode()
    env.reset()  # the drive home after the episode
    assert env.records[-1].drive_home_failures == 0
    pose = env.sim.pose
    assert math.hypot(pose.x + 2.0, pose.y + 0.5) <= 0.15
    there = build(AssistRun(seed=0, episodes=1, world="turtlebot3_world", home=(1.5, 0.5)))
    assert there.env.home.target == (1.5, 0.5)  # type: ignore[attr-defined]


def test_the_step_matched_arm_trains_to_the_assisted_runs_steps_and_the_summary_says_where_home_was(tmp_path):
    out = tmp_path / "fig6"
    args = quick(out, "--world", "house", "--arms", "dql_dwa", "dql", "dql_steps", "--hand-back", "paper")
    assert fig6_main(args) == 0
    summary = json.loads((out / "fig6_summary.json").read_text())
    protocol = summary["protocol"]
    assert (protocol["world"], protocol["home"], protocol["hand_back"]) == ("house", [0.5, 1.2], "paper")
    assert protocol["dwa_overrides"] == HAND_BACK["paper"]
    run = json.loads((out / "dql_dwa" / "seed_0" / "run.json").read_text())["run"]
    assert (run["world"], run["home"], run["dwa_overrides"]) == ("house", [0.5, 1.2], HAND_BACK["paper"])
    assisted, control = summary["arms"]["dql_dwa"], summary["arms"]["dql_steps"]
    budget = assisted["per_seed"][0]["steps"]
    assert control["per_seed"][0]["step_budget"] == budget
    assert budget <= control["steps_mean"] < budget + 25  # the budget ends training at the episode that reaches it
    assert control["episodes_mean"] >= 2 and control["greedy_collision_fraction"] is not None
    assert control["dwa_step_share"] == 0.0
    for arm in summary["arms"].values():
        assert len(arm["dwa_share_by_fifth"]) == 5
    assert summary["arms"]["dql"]["episodes"] == 2
    # run again: every arm is finished, nothing is trained again
    before = (out / "dql_steps" / "seed_0" / "metrics.csv").read_bytes()
    assert fig6_main(args) == 0
    assert (out / "dql_steps" / "seed_0" / "metrics.csv").read_bytes() == before


def test_the_step_matched_arm_needs_the_assisted_one_and_the_paper_hand_back_the_inprocess_backend(tmp_path, capsys):
    for extra, expected in (
        (["--arms", "dql", "dql_steps"], "--arms dql_steps: needs dql_dwa too"),
        (["--backend", "graph", "--hand-back", "paper"], "--hand-back: only 'ours' with --backend graph"),
    ):
        with pytest.raises(SystemExit) as exc:
            fig6_main([*extra, "--out", str(tmp_path)])
        assert exc.value.code == 2 and expected in capsys.readouterr().err
