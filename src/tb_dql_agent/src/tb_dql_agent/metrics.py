"""Per-episode metrics and their CSV files: what every run writes and the analysis reads (no torch here, so the
analysis tools do not load it)."""

from __future__ import annotations

import csv
import dataclasses
import io
import math
import os
from dataclasses import asdict, dataclass
from pathlib import Path


@dataclass(frozen=True)
class EpisodeMetrics:
    episode: int
    steps: int
    goals: int
    collision: bool
    timeout: bool
    violations: int
    epsilon: float  # the ε the episode was played with
    goal_rate: float  # the goal rate the exploration rule read after this episode (cumulative by default)
    goal_rate_trend: float
    decision: str  # what the exploration method did to ε after this episode
    episode_return: float
    loss: float
    total_goals: int
    env_steps: int
    method: str
    seed: int
    assisted_steps: int = 0  # steps another controller drove (DWA arbiter)
    takeovers: int = 0  # times another controller took over from the DQN (runs of assisted steps)
    assisted_goals: int = 0  # goals reached on steps another controller drove
    mean_max_q: float = math.nan  # the largest Q-value, averaged over the episode's greedy steps (NaN: none)
    held_steps: int = 0  # steps a person held (e-stop, teleop): not in `steps`, nothing learned from them


@dataclass(frozen=True)
class StepRecord:
    """One step, for a live view of the run (ROBOTIS's /get_action: action, score, reward)."""

    episode: int
    step: int
    action: int  # the DQN's choice
    credited: int  # the action stored with the step's reward; -1: none (a DWA command no action expresses)
    assisted: bool  # another controller (the DWA arbiter) drove the step
    reward: float
    episode_return: float  # the return so far
    max_q: float  # the largest Q-value when the action was greedy; NaN when it was random


FIELDS = [f.name for f in dataclasses.fields(EpisodeMetrics)]
# Fields a CSV, bag or checkpoint recorded before they existed lacks; such a record reads them as this default.
OPTIONAL_FIELDS = {
    f.name: f.default for f in dataclasses.fields(EpisodeMetrics) if f.default is not dataclasses.MISSING
}


def write_metrics_csv(metrics: list[EpisodeMetrics], path: Path) -> None:
    tmp = path.with_suffix(".csv.tmp")
    try:
        with open(tmp, "w", newline="") as f:
            writer = csv.DictWriter(f, fieldnames=FIELDS)
            writer.writeheader()
            writer.writerows(asdict(m) for m in metrics)
        tmp.replace(path)
    except OSError as exc:
        tmp.unlink(missing_ok=True)
        raise OSError(f"{path}: could not write the metrics: {exc.strerror or exc}") from None


def append_metrics_row(m: EpisodeMetrics, path: Path) -> None:
    """One episode's row, whole or not at all: a refused write (full disk) is cut back, so the file never ends in
    half a row; the checkpoint still holds every episode and a resume rewrites the file from it."""
    line = io.StringIO(newline="")
    csv.DictWriter(line, fieldnames=FIELDS).writerow(asdict(m))
    data = memoryview(line.getvalue().encode())
    fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)  # unbuffered: nothing left to flush at close
    size = os.fstat(fd).st_size
    try:
        while data:
            data = data[os.write(fd, data) :]
    except OSError as exc:
        os.ftruncate(fd, size)
        raise OSError(
            f"{path}: could not append episode {m.episode}: {exc.strerror or exc}; "
            "the run stops, resume continues from the last checkpoint"
        ) from None
    finally:
        os.close(fd)
