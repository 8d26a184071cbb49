"""Greedy evaluation during training: the current network plays a few episodes with ε = 0 and learns nothing.

Each round plays in an environment and with random streams of its own, built afresh (so every round starts from
the same goals and noise), and shares only the network: the training run's environment, RNGs, replay, ε and
metrics are untouched, so a run with evaluation rounds trains exactly as one without.
"""

from __future__ import annotations

import csv
import dataclasses
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path

from tb_dql_agent.agent import DQNAgent
from tb_dql_agent.config import TrainConfig
from tb_dql_agent.env import Env
from tb_dql_agent.metrics import FIELDS, EpisodeMetrics
from tb_dql_agent.task import GoalSampler

GREEDY_FIELDS = ["after_episode", *FIELDS]
# The evaluation's own streams: far from any training seed's (seed, seed + 1)
SEED_OFFSET = 1_000_003

EnvFactory = Callable[[int], "tuple[Env, GoalSampler]"]


class GreedyEvaluation:
    def __init__(self, config: TrainConfig, make_env: EnvFactory):
        """make_env(seed): a fresh environment and goal sampler for one round."""
        self.config, self.make_env = config, make_env
        self.every, self.episodes = config.run.greedy_every, config.run.greedy_episodes
        self.rows: list[dict] = []  # greedy.csv's rows: after_episode (training episodes played), then the metrics

    def due(self, episode: int) -> bool:
        return self.every > 0 and episode % self.every == 0

    def play(self, agent: DQNAgent, after_episode: int) -> list[EpisodeMetrics]:
        from tb_dql_agent.trainer import Trainer  # the trainer imports this module

        seed = self.config.run.seed + SEED_OFFSET
        config = dataclasses.replace(self.config, run=dataclasses.replace(self.config.run, seed=seed))
        env, sampler = self.make_env(seed)
        player = Trainer(config, env, sampler, learn=False, agent=agent)
        played = []
        for _ in range(self.episodes):
            m = player.run_episode(epsilon=0.0)
            if m is None:
                break
            played.append(dataclasses.replace(m, seed=self.config.run.seed))
        self.rows += [{"after_episode": after_episode, **asdict(m)} for m in played]
        return played

    def resume(self, path: Path, episode: int) -> None:
        """Continue a run checkpointed after `episode`: keep the rounds played until then, as written."""
        if not path.exists():
            return
        with open(path, newline="") as f:
            reader = csv.DictReader(f)
            if reader.fieldnames != GREEDY_FIELDS:
                raise ValueError(f"{path}: expected the columns {GREEDY_FIELDS}, got {reader.fieldnames}")
            self.rows = [r for r in reader if int(r["after_episode"]) <= episode]

    def write(self, path: Path) -> None:
        tmp = path.with_suffix(".csv.tmp")
        try:
            with open(tmp, "w", newline="") as f:
                writer = csv.DictWriter(f, fieldnames=GREEDY_FIELDS)
                writer.writeheader()
                writer.writerows(self.rows)
            tmp.replace(path)
        except OSError as exc:
            tmp.unlink(missing_ok=True)
            raise OSError(f"{path}: could not write the greedy evaluation: {exc.strerror or exc}") from None
