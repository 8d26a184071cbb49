"""The default protocol's runs, pinned: episodes written by the code before the paper's open choices became
options (data/*.csv), which the defaults must still give bit for bit."""

import csv
from pathlib import Path

from bringup_helpers import small_config

from tb_bringup.train import build
from tb_bringup.train import main as train_main
from tb_dql_agent.trainer import train
from tb_stage_sim.config import SimConfig

DATA = Path(__file__).parent / "data"


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def test_plain_train_cli_gives_the_pinned_episodes(tmp_path):
    assert train_main(["--out", str(tmp_path), "--episodes", "5", "--quiet"]) == 0
    assert rows(tmp_path / "metrics.csv") == rows(DATA / "train_default_5.csv")


def test_a_small_scenario_run_gives_the_pinned_episodes(tmp_path):
    config = small_config(
        exploration={"method": "scenario"}, run={"episodes": 12, "checkpoint_every": 0, "save_replay": False}
    )
    train(build(config, SimConfig()), tmp_path)
    assert rows(tmp_path / "metrics.csv") == rows(DATA / "train_small_scenario_12.csv")
