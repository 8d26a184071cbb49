"""Helpers shared by the agent's unit tests: a small, fast training configuration."""

from tb_dql_agent.config import default_config_path, load_config

SMALL = {
    "learner": {"replay_capacity": 5000, "target_update": 50},
    "task": {"max_steps": 60},
    "run": {"episodes": 6, "seed": 1, "checkpoint_every": 3, "save_replay": True},
}


def small_config(**sections):
    overrides = {k: dict(v) for k, v in SMALL.items()}
    for key, value in sections.items():
        overrides.setdefault(key, {}).update(value)
    return load_config(default_config_path(), overrides)


def episode_rows(n=6, method="dynamic", assisted=0):
    """Per-episode rows as the trainer writes them (the metrics CSV columns)."""
    return [
        {
            "episode": i,
            "steps": 100 + i,
            "goals": i % 3,
            "collision": i % 2 == 0,
            "timeout": False,
            "violations": 2 * i,
            "epsilon": 1.0 - 0.01 * i,
            "goal_rate": 0.1 * (i % 5),
            "goal_rate_trend": 0.01,
            "decision": "decay",
            "episode_return": -3.5 + i,
            "loss": 0.25,
            "total_goals": i,
            "env_steps": 100 * i,
            "method": method,
            "seed": 4,
            "assisted_steps": assisted,
            "takeovers": 1 if assisted else 0,
            "assisted_goals": i % 2 if assisted else 0,
            "mean_max_q": 0.5 + 0.125 * i,
            "held_steps": 0,
        }
        for i in range(1, n + 1)
    ]
