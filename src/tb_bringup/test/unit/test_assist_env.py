"""Training behind the DWA arbiter in-process (AssistEnv): deterministic, drives home between episodes, and the
Fig. 6 runner's summary of it."""

import csv
import json
import math
from dataclasses import asdict
from pathlib import Path

import numpy as np
import pytest

from tb_bringup.assist_env import AssistEnv, LocalizedPose, arbiter_params
from tb_bringup.assist_train import AssistRun, build, make_env
from tb_bringup.fig6 import main as fig6_main
from tb_slam.grid import GridSpec
from tb_slam.mapio import SavedMap
from tb_stage_sim.config import noise_profile
from tb_stage_sim.raster import rasterize
from tb_stage_sim.world import load_world

SHORT = {"task": {"max_steps": 60}, "learner": {"replay_capacity": 5000}}


def assisted_run(takeover: float = 0.17) -> tuple[list[dict], list[dict]]:
    trainer = build(AssistRun(seed=0, episodes=3, takeover_distance=takeover, overrides=SHORT))
    for _ in range(3):
        trainer.run_episode()
    env = trainer.env
    assert isinstance(env, AssistEnv)
    return [asdict(m) for m in trainer.metrics], [asdict(r) for r in env.records]


@pytest.fixture(scope="module")
def assisted():
    return assisted_run()


def test_same_seed_same_metrics_takeovers_and_drives_home(assisted):
    metrics, records = assisted
    again_metrics, again_records = assisted_run()
    # bit for bit: floats compared as they are, NaN (no update yet) as NaN
    assert json.dumps(metrics) == json.dumps(again_metrics)
    assert records == again_records
    assert sum(m["takeovers"] for m in metrics) > 0 and sum(m["assisted_steps"] for m in metrics) > 0


def test_every_episode_starts_with_a_drive_home_and_a_failed_one_teleports(assisted):
    _, records = assisted
    assert [r["drive_home_attempts"] for r in records] == [1, 1, 1]
    assert all(r["drive_home_steps"] >= 2 for r in records)  # the stop before and the stop after
    for r in records:
        assert r["teleports"] == r["drive_home_failures"] == len(r["failures"])
        for failure in r["failures"]:
            assert failure["outcome"] in ("timeout", "no_path")
            assert failure["controller"] in ("drive_home", "recovery", "rotate")
            assert len(failure["start"]) == 3 and math.hypot(*failure["start"][:2]) > 0.1  # not already home


def test_the_dql_alone_arm_is_never_assisted_but_driven_home():
    metrics, records = assisted_run(takeover=0.0)
    assert sum(m["assisted_steps"] for m in metrics) == 0 and sum(m["takeovers"] for m in metrics) == 0
    assert sum(r["drive_home_attempts"] for r in records) == 3


def test_localization_on_the_worlds_map_tracks_the_robot(maze):
    grid, (ox, oy) = rasterize(maze, 0.05)
    saved = SavedMap(grid, GridSpec(ox, oy, 0.05, grid.shape[1], grid.shape[0]), 0.0, "raster")
    run = AssistRun(seed=1, localization="saved_map", map_yaml="unused", overrides=SHORT)
    sim_config = noise_profile(run.noise)
    from tb_bringup.assist_train import slam_localization_config

    poses = LocalizedPose(saved, slam_localization_config(), sim_config, tuple(maze.spawn), seed=1)
    env = AssistEnv(maze, sim_config, arbiter_params(), poses, (grid, 0.05, (ox, oy)), seed=1)
    env.reset()
    for action in [2] * 15 + [0] * 10 + [2] * 15:
        step = env.step(action)
    truth = env.sim.pose
    assert poses.slam.updates > 0
    # gazebo odometry does not drift: the filter must keep map -> odom near the identity and the pose near truth
    assert math.hypot(*poses.map_to_odom[:2]) < 0.05
    assert math.hypot(step.pose[0] - truth.x, step.pose[1] - truth.y) < 0.05


def test_bad_localization_and_missing_map_are_named(maze):
    sim_config = noise_profile("none")
    with pytest.raises(ValueError, match="localization: expected one of .* got 'gps'"):
        make_env(AssistRun(seed=0, localization="gps"), maze, sim_config, 0.17)
    with pytest.raises(ValueError, match="map_yaml is empty"):
        make_env(AssistRun(seed=0, localization="saved_map"), maze, sim_config, 0.17)


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_fig6_inprocess_writes_the_summary(tmp_path, capsys):
    out = tmp_path / "fig6"
    args = ["--backend", "inprocess", "--noise", "none", "--seeds", "2", "--episodes", "2", "--eval-episodes", "1"]
    args += ["--map-source", "world", "--jobs", "2", "--out", str(out)]
    args += ["--overrides", "{task: {max_steps: 25}, learner: {replay_capacity: 5000}}"]
    assert fig6_main(args) == 0
    summary = json.loads((out / "fig6_summary.json").read_text())
    protocol = summary["protocol"]
    assert (protocol["backend"], protocol["noise"], protocol["localization"]) == ("inprocess", "none", "ground_truth")
    assert protocol["takeover_distance"] == {"dql_dwa": 0.17, "dql": 0.0}
    for arm in ("dql_dwa", "dql"):
        a = summary["arms"][arm]
        assert a["seeds"] == 2 and a["episodes"] == 2
        assert a["goals_ci95"][0] <= a["goals_mean"] <= a["goals_ci95"][1]
        assert a["drive_home_attempts"] == 4 and a["teleports"] == a["drive_home_failures"]
        assert 0.0 <= a["collision_episode_fraction"] <= 1.0 and a["greedy_collision_fraction"] is not None
        for seed in (0, 1):
            assert (out / arm / f"seed_{seed}" / "metrics.csv").exists()
    assert summary["arms"]["dql"]["dwa_steps_per_episode"] == 0.0
    seeds = summary["arms"]["dql_dwa"]["per_seed"]
    assert [s["seed"] for s in seeds] == [0, 1]
    expected = np.mean([s["goals"] for s in seeds])
    assert summary["arms"]["dql_dwa"]["goals_mean"] == pytest.approx(expected)
    assert (out / "fig6.png").exists() and "DQL + DWA" in capsys.readouterr().out
    # Each final checkpoint also plays greedily behind the arbiter, the DQL-alone arm's too.
    for arm in ("dql_dwa", "dql"):
        a = summary["arms"][arm]
        assert a["greedy_assisted_goals_mean"] is not None and 0.0 <= a["greedy_assisted_dwa_step_share"] <= 1.0
        assert len(rows(out / arm / "seed_0" / "eval_assisted.csv")) == 1
    # A finished run without that evaluation (one from before it existed) gets only the evaluation.
    run = out / "dql" / "seed_1"
    trained = (run / "metrics.csv").read_bytes(), (run / "checkpoint.pt").read_bytes()
    (run / "eval_assisted.csv").unlink()
    assert fig6_main(args) == 0
    assert "DQL alone seed 1: greedy evaluations only" in capsys.readouterr().out
    assert len(rows(run / "eval_assisted.csv")) == 1
    assert ((run / "metrics.csv").read_bytes(), (run / "checkpoint.pt").read_bytes()) == trained
    # --evaluations alone: the protocol's evaluation (the arbiter off) and not the one behind it.
    alone = (run / "eval.csv").read_bytes()
    for name in ("eval.csv", "eval_assisted.csv"):
        (run / name).unlink()
    assert fig6_main([*args, "--evaluations", "alone"]) == 0
    assert (run / "eval.csv").read_bytes() == alone and not (run / "eval_assisted.csv").exists()
    assert json.loads((out / "fig6_summary.json").read_text())["protocol"]["evaluations"] == ["alone"]


def test_fig6_refuses_live_slam_in_process(tmp_path, capsys):
    with pytest.raises(SystemExit) as exc:
        fig6_main(["--backend", "inprocess", "--map-source", "slam", "--out", str(tmp_path)])
    assert exc.value.code == 2 and "--map-source slam: only with --backend graph" in capsys.readouterr().err


def test_perfect_localization_follows_the_true_pose_while_odometry_drifts():
    run = AssistRun(seed=1, episodes=1, noise="lds01", localization="perfect", overrides=SHORT)
    trainer = build(run)
    env = trainer.env
    assert isinstance(env, AssistEnv)
    trainer.run_episode()
    truth, odom = env.sim.pose, env.sim.odom_pose
    x, y, yaw = env._arbiter_pose()
    assert math.hypot(x - truth.x, y - truth.y) < 1e-9 and abs(math.remainder(yaw - truth.yaw, 2 * math.pi)) < 1e-6
    # lds01's wheel slip moved odometry away from the truth: the static map -> odom would have been wrong
    assert math.hypot(odom.x - truth.x, odom.y - truth.y) > 1e-3


def test_an_arbiter_variant_reaches_the_run_and_a_bad_key_is_named(tmp_path, capsys):
    world = load_world("maze_physical", noise_profile("gazebo").robot_radius)
    run = AssistRun(seed=0, episodes=1, noise="gazebo", dwa_overrides={"release_scans": 3, "release_margin": 0.0})
    env = make_env(run, world, noise_profile("gazebo"), 0.17)
    assert (env.params.release_scans, env.params.release_margin) == (3, 0.0)
    assert env.params.home_timeout == 120.0  # the rest from dwa.yaml
    with pytest.raises(ValueError, match="release_scanz"):
        make_env(AssistRun(seed=0, dwa_overrides={"release_scanz": 3}), world, noise_profile("gazebo"), 0.17)
    with pytest.raises(SystemExit):
        fig6_main(["--backend", "graph", "--dwa-overrides", "{release_scans: 3}", "--out", str(tmp_path)])
    assert "--dwa-overrides: only with --backend inprocess" in capsys.readouterr().err


def test_a_takeover_distance_variant_reaches_the_assisted_arm_and_its_evaluation(tmp_path, capsys):
    out = tmp_path / "fig6"
    args = ["--backend", "inprocess", "--noise", "none", "--seeds", "1", "--episodes", "1", "--eval-episodes", "1"]
    args += ["--map-source", "world", "--jobs", "1", "--out", str(out), "--takeover-distance", "0.2"]
    args += ["--overrides", "{task: {max_steps: 25}, learner: {replay_capacity: 5000}}"]
    assert fig6_main(args) == 0
    summary = json.loads((out / "fig6_summary.json").read_text())
    assert summary["protocol"]["takeover_distance"] == {"dql_dwa": 0.2, "dql": 0.0}
    run = json.loads((out / "dql_dwa" / "seed_0" / "run.json").read_text())
    assert run["run"]["takeover_distance"] == 0.2
    with pytest.raises(SystemExit) as exc:
        fig6_main(["--takeover-distance", "-0.1", "--out", str(tmp_path)])
    assert exc.value.code == 2 and "--takeover-distance: expected a distance in (0, 3.5) m, got -0.1" in (
        capsys.readouterr().err
    )


def test_a_takeover_lookahead_reaches_the_assisted_arms_arbiter_and_a_bad_one_is_refused(tmp_path, capsys):
    out = tmp_path / "fig6"
    args = ["--backend", "inprocess", "--noise", "none", "--seeds", "1", "--episodes", "1", "--eval-episodes", "0"]
    args += ["--map-source", "world", "--jobs", "1", "--out", str(out), "--takeover-lookahead", "0.2"]
    args += ["--arms", "dql_dwa", "--overrides", "{task: {max_steps: 25}, learner: {replay_capacity: 5000}}"]
    assert fig6_main(args) == 0
    summary = json.loads((out / "fig6_summary.json").read_text())
    assert summary["protocol"]["takeover_lookahead"] == {"dql_dwa": 0.2}
    run = json.loads((out / "dql_dwa" / "seed_0" / "run.json").read_text())
    assert run["run"]["dwa_overrides"] == {"takeover_lookahead": 0.2}
    world = load_world("maze_physical", noise_profile("none").robot_radius)
    env = make_env(AssistRun(seed=0, dwa_overrides={"takeover_lookahead": 0.2}), world, noise_profile("none"), 0.17)
    assert env.params.takeover_lookahead == 0.2
    with pytest.raises(SystemExit) as exc:
        fig6_main(["--takeover-lookahead", "-1", "--out", str(tmp_path)])
    assert exc.value.code == 2 and "--takeover-lookahead: expected seconds in [0, 2], got -1.0" in (
        capsys.readouterr().err
    )


def test_fig6_runs_trained_as_a_population_write_what_they_write_alone(tmp_path, capsys):
    args = ["--backend", "inprocess", "--noise", "gazebo", "--seeds", "2", "--episodes", "3", "--eval-episodes", "1"]
    args += ["--map-source", "world", "--jobs", "1"]
    args += ["--overrides", "{task: {max_steps: 40}, learner: {replay_capacity: 5000, batch_size: 16}}"]
    assert fig6_main([*args, "--population", "auto", "--out", str(tmp_path / "together")]) == 0
    assert "a population of 4" in capsys.readouterr().out
    assert fig6_main([*args, "--population", "1", "--out", str(tmp_path / "alone")]) == 0
    assert "a population of 1" in capsys.readouterr().out
    names = ("metrics.csv", "assist.csv", "drive_home_failures.json", "eval.csv", "eval_assisted.csv")
    for arm in ("dql_dwa", "dql"):
        for seed in (0, 1):
            run = Path(arm) / f"seed_{seed}"
            for name in names:
                together, alone = tmp_path / "together" / run / name, tmp_path / "alone" / run / name
                assert together.read_bytes() == alone.read_bytes(), f"{run / name} differs"
    learned = rows(tmp_path / "together" / "dql_dwa" / "seed_0" / "metrics.csv")
    assert any(r["loss"] not in ("", "nan") for r in learned)  # the members did learn
    with pytest.raises(SystemExit) as exit_:
        fig6_main([*args, "--population", "0", "--out", str(tmp_path / "none")])
    assert exit_.value.code == 2
    assert "--population: expected a positive integer or 'auto', got '0'" in capsys.readouterr().err


@pytest.mark.parametrize("noise,localization", [("gazebo", "ground_truth"), ("lds01", "perfect"), ("lds01", "saved")])
def test_an_assisted_run_continued_from_its_checkpoint_equals_the_uninterrupted_one(
    tmp_path, maze, noise, localization
):
    from tb_bringup.assist_train import run_group
    from tb_dql_agent.population import train_population
    from tb_dql_agent.trainer import RunFiles
    from tb_slam.mapio import save_map

    map_yaml = ""
    if localization == "saved":
        grid, (ox, oy) = rasterize(maze, 0.05)
        map_yaml = str(
            save_map(tmp_path / "maze", grid / 100.0, GridSpec(ox, oy, 0.05, grid.shape[1], grid.shape[0]))[0]
        )
        localization = "saved_map"
    over = {**SHORT, "run": {"checkpoint_every": 2}}
    run = AssistRun(3, 5, noise=noise, localization=localization, map_yaml=map_yaml, eval_episodes=0, overrides=over)
    run_group([(run, tmp_path / "straight")])
    # the same run stopped after its second episode (its checkpoint), then continued by a new trainer
    files = RunFiles(build(run), tmp_path / "resumed", resume=True)

    def stop_after_two(_: int, m) -> None:
        files.trainer.stop_requested = m.episode >= 2

    train_population([files], on_episode=stop_after_two)
    assert len(rows(tmp_path / "resumed" / "metrics.csv")) == 2
    run_group([(run, tmp_path / "resumed")])
    for name in ("metrics.csv", "assist.csv", "drive_home_failures.json", "resets.json"):
        straight, resumed = (tmp_path / d / name for d in ("straight", "resumed"))
        assert resumed.read_bytes() == straight.read_bytes(), name
    straight = rows(tmp_path / "straight" / "metrics.csv")
    assert len(straight) == 5 and sum(int(r["takeovers"]) for r in straight) > 0


def test_a_failed_drive_home_is_recorded_with_its_start_and_controller_then_teleports(caplog):
    from tb_stage_sim.simulator import Pose2D

    run = AssistRun(seed=0, episodes=1, overrides=SHORT, dwa_overrides={"home_timeout": 1.0})  # 5 steps to get home
    env = build(run).env
    assert isinstance(env, AssistEnv)
    env.sim.teleport(Pose2D(1.5, 0.0, 0.0))
    env.reset()
    (record,) = env.records
    assert (record.drive_home_failures, record.teleports) == (1, 1)
    (failure,) = record.failures
    assert failure["outcome"] == "timeout" and failure["controller"] in ("drive_home", "recovery", "rotate")
    assert math.hypot(failure["start"][0] - 1.5, failure["start"][1]) < 0.01
    assert "drive home to (0.00, 0.00) failed (timeout) from (1.50, 0.00, 0.00 rad)" in caplog.text
    assert env.sim.pose == Pose2D(*env.sim.world.spawn)  # the simulator's reset
