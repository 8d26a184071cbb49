"""Helpers shared by the agent's unit tests: a small, fast training configuration."""

from tb_dql_agent.config import load_config
from tb_dql_agent.train import DEFAULT_CONFIG

SMALL = {
    "learner": {"replay_capacity": 5000, "target_update": 50},
    "task": {"max_steps": 60},
    "run": {"episodes": 6, "seed": 1, "checkpoint_every": 3, "save_replay": True},
}


def small_config(**sections):
    overrides = {k: dict(v) for k, v in SMALL.items()}
    for key, value in sections.items():
        overrides.setdefault(key, {}).update(value)
    return load_config(DEFAULT_CONFIG, overrides)
