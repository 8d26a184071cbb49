"""Fig. 4 as an experiment: variants, greedy evaluation, the summary and bad input."""

import csv
import json
import re

import numpy as np
import pytest
import torch
from bringup_helpers import small_config

from tb_bringup.claims import claims_entry
from tb_bringup.fig4 import main as fig4_main
from tb_bringup.fig4_variants import load_variants
from tb_bringup.results import convergence_episode, goal_rate_auc, plot_fig4, windowed_goal_rate
from tb_bringup.train import build, greedy_evaluation
from tb_common.config import ConfigError
from tb_dql_agent.checkpoint import load_checkpoint
from tb_dql_agent.config import default_config_path
from tb_dql_agent.trainer import train
from tb_stage_sim.config import SimConfig, noise_profile

SMALL_TRAIN = "task: {max_steps: 30}\nlearner: {replay_capacity: 2000, target_update: 50}\nrun: {checkpoint_every: 0}\n"


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_greedy_evaluation_leaves_training_as_it_was(tmp_path):
    greedy_run = {"greedy_every": 2, "greedy_episodes": 2, "episodes": 4, "checkpoint_every": 2}
    plain = small_config(run={"episodes": 4, "checkpoint_every": 2})
    train(build(plain, SimConfig()), tmp_path / "plain")
    evaluated = small_config(run=greedy_run)
    train(build(evaluated, SimConfig()), tmp_path / "greedy", greedy=greedy_evaluation(evaluated, SimConfig()))
    assert rows(tmp_path / "greedy" / "metrics.csv") == rows(tmp_path / "plain" / "metrics.csv")
    a, b = (load_checkpoint(tmp_path / d / "checkpoint.pt") for d in ("plain", "greedy"))
    for name, tensor in a["agent"]["q"].items():
        assert torch.equal(tensor, b["agent"]["q"][name]), name
    greedy = rows(tmp_path / "greedy" / "greedy.csv")
    assert [r["after_episode"] for r in greedy] == ["2", "2", "4", "4"]
    assert {r["epsilon"] for r in greedy} == {"0.0"} and {r["decision"] for r in greedy} == {"eval"}
    assert {r["seed"] for r in greedy} == {"1"}
    # Stopped after 2 episodes and resumed: the same rounds, none twice.
    split = small_config(run=greedy_run | {"episodes": 2})
    train(build(split, SimConfig()), tmp_path / "split", greedy=greedy_evaluation(split, SimConfig()))
    train(
        build(evaluated, SimConfig()), tmp_path / "split", resume=True, greedy=greedy_evaluation(evaluated, SimConfig())
    )
    assert rows(tmp_path / "split" / "greedy.csv") == greedy


@pytest.mark.parametrize("robotis,terminal", [(False, 0.0), (True, 1.0)])
def test_a_timeout_is_terminal_only_for_robotis_learner(robotis, terminal):
    trainer = build(small_config(learner={"robotis": robotis}, task={"max_steps": 20}), SimConfig())
    assert trainer.run_episode().timeout  # seed 1's first 20 steps hit nothing
    assert float(trainer.replay.done[: trainer.replay.filled].sum()) == terminal


def test_robotis_goal_grid_needs_a_world_it_fits():
    config = small_config(task={"goal_sampling": "robotis"}, run={"world": "maze_physical"})
    with pytest.raises(ConfigError, match=r"task.goal_sampling 'robotis': \d+ grid goals"):
        build(config, SimConfig())
    trainer = build(small_config(task={"goal_sampling": "robotis"}), SimConfig())
    trainer.run_episode()
    goal = trainer.task.current_goal()
    assert goal[0] * 10 == pytest.approx(round(goal[0] * 10)) and abs(goal[0]) <= 1.2


def test_shipped_variants_load_and_the_default_is_gazebo_noise():
    variants = load_variants()
    paper = variants.get(variants.default)
    assert paper.noise == "gazebo" and paper.sim_config() == noise_profile("gazebo")
    assert variants.get("noise_free").noise == "none"
    config = variants.get("episode_subtractive").config(default_config_path())
    assert (config.exploration.goal_rate, config.exploration.epsilon_step) == ("episode", "subtractive")
    assert config.run.greedy_every == 100 and config.run.greedy_episodes == 20


def write_variants(path, extra=""):
    path.write_text(
        "default: quick\ncommon: {run: {greedy_every: 2, greedy_episodes: 1}}\nvariants:\n"
        "  quick: {description: small, noise: gazebo, train: {exploration: {goal_rate: window, goal_rate_window: 2}}}\n"
        + extra
    )
    return path


def test_fig4_writes_the_summary(tmp_path, capsys):
    variants = write_variants(tmp_path / "v.yaml")
    (tmp_path / "t.yaml").write_text(SMALL_TRAIN)
    out = tmp_path / "out"
    args = ["--variants", str(variants), "--config", str(tmp_path / "t.yaml"), "--seeds", "2", "--episodes", "2"]
    assert fig4_main([*args, "--out", str(out), "--jobs", "2"]) == 0
    summary = json.loads((out / "fig4_summary.json").read_text())
    assert summary["variant"] == "quick" and summary["noise"] == "gazebo"
    assert set(summary["methods"]) == {"static", "scenario", "dynamic"}
    assert summary["claims"] == claims_entry(summary["methods"])
    assert set(summary["claims"]) == {"violations", "goals", "convergence"}
    for method, s in summary["methods"].items():
        finals = [float(rows(out / f"{method}_s{seed}" / "metrics.csv")[-1]["total_goals"]) for seed in (0, 1)]
        assert s["total_goals"]["values"] == finals and s["total_goals"]["mean"] == pytest.approx(np.mean(finals))
        lo, hi = s["violations_per_episode"]["ci95"]
        assert lo <= s["violations_per_episode"]["mean"] <= hi
        assert [r["after_episode"] for r in s["greedy"]["rounds"]] == [2]
        assert s["greedy"]["final"]["goals_per_episode"]["n"] == 2
        assert {"convergence_episode", "goal_rate_auc", "final_epsilon"} <= set(s)
    assert (out / "fig4.png").stat().st_size > 0
    # The same directory with another protocol is refused, the runs already there are not mixed with it.
    assert fig4_main([*args, "--noise", "none", "--out", str(out)]) == 2
    assert "holds runs of noise 'gazebo', not noise 'none'; choose another --out" in capsys.readouterr().err
    # The same config from another checkout (a worktree, a moved clone) continues the sweep; other contents do not.
    (tmp_path / "elsewhere").mkdir()
    moved = tmp_path / "elsewhere" / "t.yaml"
    moved.write_text(SMALL_TRAIN)
    again = [a if a != str(tmp_path / "t.yaml") else str(moved) for a in args]
    assert fig4_main([*again, "--methods", "static", "dynamic", "--out", str(out), "--plot-only"]) == 0
    assert "claims" not in json.loads((out / "fig4_summary.json").read_text())  # no scenario runs: no verdict
    capsys.readouterr()
    moved.write_text(SMALL_TRAIN.replace("target_update: 50", "target_update: 60"))
    assert fig4_main([*again, "--methods", "static", "dynamic", "--out", str(out), "--plot-only"]) == 2
    err = capsys.readouterr().err
    assert f"holds runs of the training config of '{tmp_path / 't.yaml'}', not the training config of '{moved}'" in err


def test_populations_write_what_runs_one_per_process_write(tmp_path):
    """--population only chooses how runs share processes: one population of 4 and four of 1 give the same files."""
    variants = write_variants(tmp_path / "v.yaml")
    (tmp_path / "t.yaml").write_text(SMALL_TRAIN)
    args = ["--variants", str(variants), "--config", str(tmp_path / "t.yaml"), "--seeds", "2", "--episodes", "2"]
    args += ["--methods", "static", "dynamic"]
    assert fig4_main([*args, "--out", str(tmp_path / "one"), "--jobs", "1", "--population", "4"]) == 0
    assert fig4_main([*args, "--out", str(tmp_path / "alone"), "--jobs", "2", "--population", "1"]) == 0
    for run in ("static_s0", "static_s1", "dynamic_s0", "dynamic_s1"):
        for name in ("metrics.csv", "greedy.csv"):
            assert (tmp_path / "one" / run / name).read_text() == (tmp_path / "alone" / run / name).read_text()


def test_products_are_part_of_the_protocol_and_reach_every_run(tmp_path, capsys):
    """--products sets learner.products of every run; a folder holds one library's rounding, so the same sweep with
    the config's own products is refused rather than mixed."""
    variants = write_variants(tmp_path / "v.yaml")
    (tmp_path / "t.yaml").write_text(SMALL_TRAIN)
    out = tmp_path / "out"
    args = ["--variants", str(variants), "--config", str(tmp_path / "t.yaml"), "--seeds", "1", "--episodes", "1"]
    args += ["--methods", "static", "--out", str(out)]
    assert fig4_main([*args, "--products", "numpy"]) == 0
    assert json.loads((out / "protocol.json").read_text())["train"]["learner"] == {"products": "numpy"}
    checkpoint = load_checkpoint(out / "static_s0" / "checkpoint.pt")
    assert checkpoint["config"]["learner"]["products"] == "numpy"
    capsys.readouterr()
    assert fig4_main(args) == 2
    err = capsys.readouterr().err
    assert "holds runs of train {" in err and "'products': 'numpy'" in err and "choose another --out" in err


@pytest.mark.cpu
def test_products_the_cpu_cannot_run_are_one_line_and_exit_2_before_any_run(tmp_path, capsys, monkeypatch):
    from tb_dql_agent import openblas

    monkeypatch.setattr(openblas, "cpu_features", lambda: {"AVX2": True, "FMA3": True})
    out = tmp_path / "out"
    assert fig4_main(["--products", "openblas-skylakex", "--out", str(out), "--episodes", "1", "--seeds", "1"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert "fig4: --products: learner.products: openblas-skylakex needs a CPU with AVX512F" in err
    assert "this one lacks AVX512F, AVX512CD, AVX512BW, AVX512DQ, AVX512VL" in err
    assert not out.exists()


def test_variant_list_names_every_variant(capsys):
    assert fig4_main(["--variant", "list"]) == 0
    listed = capsys.readouterr().out
    assert all(name in listed for name in load_variants().variants)


@pytest.mark.parametrize(
    "args,extra,message",
    [
        (["--variant", "fastest"], "", r"unknown variant 'fastest'; valid: quick, bad"),
        (
            [],
            "  bad: {train: {exploration: {goal_rate: weekly}}}\n",
            r"variant 'bad': .*'exploration.goal_rate': expected one of \('cumulative', 'episode', 'window'\), "
            r"got 'weekly'",
        ),
        (
            [],
            "  bad: {train: {exploration: {goal_rate: window, goal_rate_window: 0}}}\n",
            r"variant 'bad': .*'exploration.goal_rate_window': expected a positive integer \(episodes\), got 0",
        ),
        (
            [],
            "  bad: {train: {exploration: {goal_rate: episode, goal_rate_window: 20}}}\n",
            r"variant 'bad': train.exploration.goal_rate_window is set but exploration.goal_rate is 'episode'",
        ),
        ([], "  bad: {noise: loud}\n", r"variant 'bad': noise 'loud': expected one of \['gazebo'"),
        ([], "  bad: {train: {run: {seed: 3}}}\n", r"variant 'bad': train.run.seed is set by the runner"),
        (["--noise", "loud"], "", r"--noise 'loud': expected one of"),
        (["--population", "0"], "", r"--population: expected a positive integer or 'auto', got '0'"),
        (["--rebalance", "-1"], "", r"--rebalance: expected episodes >= 0, got -1"),
        (
            ["--episodes", "100000000", "--variant", "bad"],
            "  bad: {noise: none, train: {learner: {replay_capacity: 1000000000}}}\n",
            r"population: 3 runs need up to .* GiB of replay memory .* GiB available",
        ),
    ],
)
def test_bad_variants_are_one_line_and_exit_2_before_any_run(tmp_path, capsys, args, extra, message):
    extra = extra or "  bad: {noise: none}\n"
    variants = write_variants(tmp_path / "v.yaml", extra)
    out = tmp_path / "out"
    assert fig4_main(["--variants", str(variants), "--out", str(out), "--episodes", "1", "--seeds", "1", *args]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1
    assert re.search(message, err), err
    assert not out.exists()


def test_windowed_goal_rate_convergence_and_auc():
    goals = np.array([0, 0, 1, 1, 3, 3, 3, 3])
    np.testing.assert_allclose(windowed_goal_rate(goals, 2), [0 / 2, 1 / 3, 2 / 4, 4 / 6, 6 / 8, 6 / 8, 6 / 8])
    # final 2-episode rate 0.75: the window ending at episode 5 reads 0.67, 89 % of it, the one at 6 reads 0.75
    assert convergence_episode(goals, window=2, fraction=0.85) == 5
    assert convergence_episode(goals, window=2, fraction=0.9) == 6
    assert np.isnan(convergence_episode(np.zeros(5), window=2))
    assert goal_rate_auc(np.array([1, 1])) == pytest.approx((1 / 2 + 2 / 4) / 2)
    early, late = np.array([3, 3, 0, 0]), np.array([0, 0, 3, 3])  # same goals, reached sooner
    assert goal_rate_auc(early) > goal_rate_auc(late)
    with pytest.raises(ValueError, match="window must be >= 1, got 0"):
        windowed_goal_rate(goals, 0)


def test_figure_has_the_greedy_and_cumulative_violation_panels(tmp_path):
    n = 6
    run = {
        k: np.arange(n, dtype=float) for k in ("episode", "violations", "total_goals", "goals", "goal_rate", "epsilon")
    }
    greedy = {"after_episode": np.array([3.0, 3.0, 6.0, 6.0]), "goals": np.ones(4), "collision": np.zeros(4)}
    out = plot_fig4({"static": [run, run]}, tmp_path / "f.png", greedy={"static": [greedy, greedy]})
    assert out.stat().st_size > 0
