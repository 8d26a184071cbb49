"""Fig. 6's numbers from run directories (DIR/<arm>/seed_<k>/): one summary per arm, across seeds, written as
fig6_summary.json. Runs of either backend read alike; what a backend does not record (the graph keeps no
per-episode contact or teleport counts) is null."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from tb_bringup.results import mean_ci, read_metrics

# key in the summary, label in the table and plot
ARMS = {"dql_dwa": "DQL + DWA", "dql": "DQL alone", "dql_steps": "DQL alone, step-matched"}
# The control arm: DQL alone trained for as many agent steps as DQL + DWA's run of the same seed (its episodes are
# however many that takes), so "assisted training gives a better DQN" is not "more experience gives a better DQN"
STEP_MATCHED = "dql_steps"
FIFTHS = 5


def seed_dirs(arm_dir: Path) -> list[Path]:
    return sorted((p for p in arm_dir.glob("seed_*") if p.is_dir()), key=lambda p: int(p.name.removeprefix("seed_")))


def episodes_done(run: Path) -> int:
    try:
        return len(read_metrics(run / "metrics.csv")["episode"])
    except (OSError, ValueError):
        return 0


def read_records(run: Path) -> dict[str, np.ndarray] | None:
    path = run / "assist.csv"
    if not path.exists():
        return None
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return None
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def _mean(values: list[float]) -> float | None:
    return float(np.mean(values)) if values else None


def step_budget(run: Path) -> int | None:
    """The step budget a step-matched run trained to (run.json), None for a run without one."""
    try:
        budget = json.loads((run / "run.json").read_text())["run"].get("step_budget", 0)
    except (OSError, ValueError, KeyError):
        return None
    return int(budget) or None


def share_by_fifth(steps: np.ndarray, dwa_steps: np.ndarray) -> list[float | None]:
    """The DWA's share of the steps in each fifth of the episodes, in order (a fifth with no steps: None)."""
    shares = []
    for part_steps, part_dwa in zip(np.array_split(steps, FIFTHS), np.array_split(dwa_steps, FIFTHS), strict=True):
        total = float(part_steps.sum())
        shares.append(float(part_dwa.sum()) / total if total else None)
    return shares


def seed_summary(run: Path, episodes: int | None) -> dict:
    """One run's figures over its first `episodes` episodes (None: all, a step-matched run's)."""
    m = read_metrics(run / "metrics.csv")
    n = len(m["episode"]) if episodes is None else min(episodes, len(m["episode"]))
    steps = m["steps"][:n]
    assisted = m["assisted_steps"][:n]
    goals = m["goals"][:n]
    # the per-episode goals reached on DWA-driven steps, when the metrics carry them
    assisted_goals = float(m["assisted_goals"][:n].sum()) if "assisted_goals" in m else None
    out: dict = {
        "seed": int(m["seed"][0]),
        "episodes": n,
        "goals": float(m["total_goals"][n - 1]),
        "goals_on_dwa_steps": assisted_goals,
        "goals_on_dqn_steps": None if assisted_goals is None else float(goals.sum()) - assisted_goals,
        "collisions": int(m["collision"][:n].sum()),
        "takeovers": int(m["takeovers"][:n].sum()) if "takeovers" in m else None,
        "dwa_steps": int(assisted.sum()),
        "steps": int(steps.sum()),
        "dwa_share_by_fifth": share_by_fifth(steps, assisted),
        "step_budget": step_budget(run),
    }
    records = read_records(run)
    if records is not None:
        k = min(n, len(records["episode"]))
        for key in ("contacts", "drive_home_contacts", "drive_home_attempts", "drive_home_failures", "teleports"):
            out[key] = int(records[key][:k].sum())
    else:
        resets = json.loads((run / "resets.json").read_text()) if (run / "resets.json").exists() else {}
        out |= {
            "contacts": None,
            "drive_home_contacts": None,
            "drive_home_attempts": resets.get("drive_home"),
            "drive_home_failures": resets.get("failed"),
            "teleports": resets.get("failed") if resets.get("fallback") else None,
        }
    for name, key in (("eval.csv", "greedy"), ("eval_assisted.csv", "greedy_assisted")):
        if (run / name).exists():
            e = read_metrics(run / name)
            out[f"{key}_episodes"] = len(e["episode"])
            out[f"{key}_goals"] = float(e["total_goals"][-1])
            out[f"{key}_collisions"] = int(e["collision"].sum())
            out[f"{key}_dwa_steps"] = int(e["assisted_steps"].sum())
            out[f"{key}_steps"] = int(e["steps"].sum())
    return out


def greedy_summary(per_seed: list[dict], key: str) -> dict:
    """greedy: the final checkpoint at epsilon 0 with the arbiter off; greedy_assisted: behind it."""
    runs = [s for s in per_seed if f"{key}_goals" in s]
    episodes = sum(s[f"{key}_episodes"] for s in runs)
    steps = sum(s[f"{key}_steps"] for s in runs)
    goals = [np.array([s[f"{key}_goals"]]) for s in runs]
    collided = [np.array([s[f"{key}_collisions"] / s[f"{key}_episodes"]]) for s in runs]
    goals_ci = [float(v[0]) for v in mean_ci(goals)[1:]] if runs else None
    collided_ci = [float(v[0]) for v in mean_ci(collided)[1:]] if runs else None
    return {
        f"{key}_goals_mean": _mean([s[f"{key}_goals"] for s in runs]),
        f"{key}_goals_ci95": goals_ci,
        f"{key}_collision_fraction": sum(s[f"{key}_collisions"] for s in runs) / episodes if episodes else None,
        f"{key}_collision_ci95": collided_ci,  # over the seeds' collision fractions
        f"{key}_dwa_step_share": sum(s[f"{key}_dwa_steps"] for s in runs) / steps if steps else None,
    }


def _total(per_seed: list[dict], key: str) -> int | None:
    values = [s[key] for s in per_seed]
    return None if any(v is None for v in values) else int(sum(values))


def arm_summary(per_seed: list[dict]) -> dict:
    goals = [np.array([s["goals"]]) for s in per_seed]
    mean, lo, hi = mean_ci(goals)
    episodes = sum(s["episodes"] for s in per_seed)
    steps = sum(s["steps"] for s in per_seed)
    dwa_goals = [s["goals_on_dwa_steps"] for s in per_seed]
    known = None not in dwa_goals
    takeovers = _total(per_seed, "takeovers")
    fifths = [
        None
        if any(s["dwa_share_by_fifth"][k] is None for s in per_seed)
        else float(np.mean([s["dwa_share_by_fifth"][k] for s in per_seed]))
        for k in range(FIFTHS)
    ]
    return {
        "seeds": len(per_seed),
        "episodes": min(s["episodes"] for s in per_seed),
        "episodes_mean": episodes / len(per_seed),
        "steps_mean": steps / len(per_seed),
        "goals_mean": float(mean[0]),
        "goals_ci95": [float(lo[0]), float(hi[0])],
        "goals_on_dqn_steps": _mean([s["goals_on_dqn_steps"] for s in per_seed]) if known else None,
        "goals_on_dwa_steps": _mean(dwa_goals) if known else None,
        "collision_episode_fraction": sum(s["collisions"] for s in per_seed) / episodes,
        "contacts": _total(per_seed, "contacts"),
        "drive_home_contacts": _total(per_seed, "drive_home_contacts"),
        "takeovers_per_episode": None if takeovers is None else takeovers / episodes,
        "dwa_steps_per_episode": sum(s["dwa_steps"] for s in per_seed) / episodes,
        "dwa_step_share": sum(s["dwa_steps"] for s in per_seed) / steps if steps else math.nan,
        "dwa_share_by_fifth": fifths,  # each seed's share in each fifth of its episodes, averaged over the seeds
        "drive_home_attempts": _total(per_seed, "drive_home_attempts"),
        "drive_home_failures": _total(per_seed, "drive_home_failures"),
        "teleports": _total(per_seed, "teleports"),
        **greedy_summary(per_seed, "greedy"),
        **greedy_summary(per_seed, "greedy_assisted"),
        "per_seed": per_seed,
    }


def summarize(out: Path, protocol: dict, episodes: int) -> tuple[dict, dict[str, list[dict[str, np.ndarray]]]]:
    """The summary of every finished run under `out`, and each arm's metrics for the plot (by the arm's label)."""
    arms: dict = {}
    curves: dict[str, list[dict[str, np.ndarray]]] = {}
    for arm, label in ARMS.items():
        if arm == STEP_MATCHED:  # finished when it wrote run.json: its episodes are whatever the budget took
            done = [run for run in seed_dirs(out / arm) if step_budget(run) is not None]
        else:
            done = [run for run in seed_dirs(out / arm) if episodes_done(run) >= episodes]
        if not done:
            continue
        arms[arm] = arm_summary([seed_summary(run, None if arm == STEP_MATCHED else episodes) for run in done])
        curves[label] = [read_metrics(run / "metrics.csv") for run in done]
    return {"protocol": protocol, "arms": arms}, curves


def write_summary(summary: dict, path: Path) -> Path:
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(summary, indent=1, allow_nan=False) + "\n")
    tmp.replace(path)
    return path
