"""The default protocol's runs, pinned: episodes written by the code before the paper's open choices became
options (data/*.csv), which the defaults must still give bit for bit."""

import csv
import math
from pathlib import Path

import pytest
from bringup_helpers import small_config

from tb_bringup.train import build
from tb_bringup.train import main as train_main
from tb_dql_agent.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from tb_dql_agent.trainer import train
from tb_stage_sim.config import SimConfig

DATA = Path(__file__).parent / "data"
NEW_FIELDS = {
    "task": ["goal_sampling"],
    "learner": ["robotis"],
    "exploration": ["goal_rate", "goal_rate_window", "epsilon_step", "violation_count"],
    "run": ["greedy_every", "greedy_episodes", "tensorboard"],
}


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


# Read to float rounding: OpenBLAS picks its kernels by CPU (the pins come from an AVX-512 Xeon; an AVX2 EPYC's
# products round the last digits of the mean loss otherwise). Every other column, the trajectory, is pinned bit for bit.
ROUNDED = {"loss": 1e-5}


def pinned(new, old):
    """The new run's rows in the pinned file's columns (columns added since are not pinned), and the pinned rows,
    with the ROUNDED columns replaced by the pinned value where they agree to that relative tolerance."""
    columns = list(old[0])
    got = [{k: r[k] for k in columns} for r in new]
    for g, w in zip(got, old, strict=False):
        for k, rtol in ROUNDED.items():
            if g[k] != w[k] and math.isclose(float(g[k]), float(w[k]), rel_tol=rtol):
                g[k] = w[k]
    return got, old


def test_plain_train_cli_gives_the_pinned_episodes(tmp_path):
    assert train_main(["--out", str(tmp_path), "--episodes", "5", "--quiet"]) == 0
    got, want = pinned(rows(tmp_path / "metrics.csv"), rows(DATA / "train_default_5.csv"))
    assert got == want


def test_a_small_scenario_run_gives_the_pinned_episodes(tmp_path):
    config = small_config(
        exploration={"method": "scenario"}, run={"episodes": 12, "checkpoint_every": 0, "save_replay": False}
    )
    train(build(config, SimConfig()), tmp_path)
    got, want = pinned(rows(tmp_path / "metrics.csv"), rows(DATA / "train_small_scenario_12.csv"))
    assert got == want


def test_a_checkpoint_written_before_the_options_existed_resumes(tmp_path):
    train(build(small_config(run={"episodes": 2}), SimConfig()), tmp_path)
    state = load_checkpoint(tmp_path / "checkpoint.pt")
    for section, names in NEW_FIELDS.items():
        for name in names:
            del state["config"][section][name]
    save_checkpoint(state, tmp_path / "checkpoint.pt")
    resumed = build(small_config(run={"episodes": 3}), SimConfig())
    assert [m.episode for m in train(resumed, tmp_path, resume=True)] == [1, 2, 3]
    changed = build(small_config(run={"episodes": 3}, exploration={"goal_rate": "episode"}), SimConfig())
    with pytest.raises(CheckpointError, match=r"different exploration settings: \['goal_rate'\]"):
        train(changed, tmp_path, resume=True)
