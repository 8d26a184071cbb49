"""TensorBoard scalars beside metrics.csv, one point per episode, as CleanRL and SB3 users expect: `tensorboard
--logdir OUT` shows every run under OUT (a sweep: one run per folder)."""

from __future__ import annotations

import math
from pathlib import Path

from tb_dql_agent.metrics import EpisodeMetrics


def scalars(m: EpisodeMetrics, wall_seconds: float) -> dict[str, float]:
    """Tag -> value for one episode (the step is its number); CleanRL's charts/ and losses/ groups."""
    return {
        "charts/epsilon": m.epsilon,
        "charts/goals": m.goals,
        "charts/total_goals": m.total_goals,
        "charts/goal_rate": m.goal_rate,
        "charts/violations": m.violations,
        "charts/collision": float(m.collision),
        "charts/episode_return": m.episode_return,
        "charts/episode_steps": m.steps,
        "losses/td_loss": m.loss,
        "losses/mean_max_q": m.mean_max_q,
        "assist/takeovers": m.takeovers,
        "assist/dwa_steps": m.assisted_steps,
        "assist/goals_on_dwa_steps": m.assisted_goals,
        "charts/steps_per_second": m.steps / wall_seconds if wall_seconds > 0 else math.nan,
    }


class ScalarLog:
    """An event file in the run's folder. Resuming at episode N drops what a killed run wrote after its last
    checkpoint (TensorBoard's purge_step), so each episode appears once."""

    def __init__(self, out_dir: Path, resumed_at: int = 0):
        # torch's writer imports tensorboard: loaded only by a run that writes
        from torch.utils.tensorboard import SummaryWriter

        self.writer = SummaryWriter(str(out_dir), purge_step=resumed_at + 1 if resumed_at else None)

    def episode(self, m: EpisodeMetrics, wall_seconds: float) -> None:
        for tag, value in scalars(m, wall_seconds).items():
            if not math.isnan(value):  # no point rather than a NaN one (no update, no greedy step yet)
                self.writer.add_scalar(tag, value, m.episode)

    def close(self) -> None:
        self.writer.close()
