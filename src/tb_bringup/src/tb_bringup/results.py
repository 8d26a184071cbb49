"""Per-episode metrics tables → the paper's figures (mean and 95% CI across seeds) and summary tables."""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tb_dql_agent.metrics import OPTIONAL_FIELDS

COLORS = {"static": "tab:blue", "scenario": "tab:orange", "dynamic": "tab:green"}
LABELS = {"static": "DQL (static ε)", "scenario": "Scenario-Based DRL", "dynamic": "Dynamic ε (ours)"}


def read_metrics(path: Path) -> dict[str, np.ndarray]:
    """A metrics CSV as columns of floats (booleans as 0/1); strings are kept as object arrays. A column the run
    was written without (metrics.OPTIONAL_FIELDS: added since) reads as its default, as a checkpoint does."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError(f"{path}: no episodes")
    columns: dict[str, np.ndarray] = {}
    for key in rows[0]:
        values = [r[key] for r in rows]
        try:
            columns[key] = np.array([float(v == "True") if v in ("True", "False") else float(v) for v in values])
        except ValueError:
            columns[key] = np.array(values, dtype=object)
    for key, default in OPTIONAL_FIELDS.items():
        columns.setdefault(key, np.full(len(rows), float(default)))
    return columns


def mean_ci(runs: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean and a 95% t-interval across runs, over the episodes all runs have."""
    n = min(len(r) for r in runs)
    data = np.stack([np.asarray(r[:n], dtype=float) for r in runs])
    mean = data.mean(axis=0)
    if len(runs) < 2:
        return mean, mean, mean
    t = {2: 12.706, 3: 4.303, 4: 3.182, 5: 2.776, 6: 2.571, 7: 2.447, 8: 2.365, 9: 2.306, 10: 2.262}
    half = t.get(len(runs), 1.96) * data.std(axis=0, ddof=1) / math.sqrt(len(runs))
    return mean, mean - half, mean + half


def smooth(x: np.ndarray, window: int) -> np.ndarray:
    if window <= 1 or len(x) < window:
        return x
    kernel = np.ones(window) / window
    return np.convolve(np.pad(x, (window - 1, 0), mode="edge"), kernel, mode="valid")


def cumulative_goal_rate(goals: np.ndarray) -> np.ndarray:
    """Goals reached ÷ goals assigned since the first episode, after each episode (an episode assigns one goal at
    its start and one more per goal reached): the default reading, whatever reading a run's rule used."""
    g = np.cumsum(np.asarray(goals, dtype=float))
    return g / (g + np.arange(1, len(g) + 1))


def windowed_goal_rate(goals: np.ndarray, window: int) -> np.ndarray:
    """Goals reached ÷ goals assigned over the last `window` episodes, for each episode from the `window`-th on."""
    if window < 1:
        raise ValueError(f"windowed goal rate: window must be >= 1, got {window}")
    g = np.asarray(goals, dtype=float)
    if len(g) < window:
        return np.empty(0)
    reached = np.convolve(g, np.ones(window), mode="valid")
    return reached / (reached + window)


def convergence_episode(goals: np.ndarray, window: int = 50, fraction: float = 0.9) -> float:
    """The first episode at which the `window`-episode goal rate reaches `fraction` of its final value (NaN when
    that value is 0: nothing was learned); a run shorter than `window` uses all its episodes as the window."""
    window = min(window, len(goals))
    rate = windowed_goal_rate(goals, window)
    if not len(rate) or rate[-1] <= 0:
        return math.nan
    return float(np.nonzero(rate >= fraction * rate[-1])[0][0] + window)


def goal_rate_auc(goals: np.ndarray) -> float:
    """Area under the cumulative goal-rate curve per episode (in [0, 1]): high for a run that is good early."""
    return float(cumulative_goal_rate(goals).mean())


def interval(values: Iterable[float]) -> dict:
    """Mean and 95 % t-interval across runs (NaN runs left out and counted)."""
    v = np.array(list(values), dtype=float)
    ok = v[~np.isnan(v)]
    out: dict = {"n": int(len(ok)), "of": int(len(v)), "values": [None if math.isnan(x) else float(x) for x in v]}
    if not len(ok):
        return out | {"mean": None, "ci95": None}
    mean, lo, hi = mean_ci([np.array([x]) for x in ok])
    ci = [float(lo[0]), float(hi[0])] if len(ok) > 1 else None  # one run has no interval
    return out | {"mean": float(mean[0]), "ci95": ci}


def greedy_rounds(runs: list[dict[str, np.ndarray]]) -> list[dict]:
    """Per greedy evaluation round (after_episode), the goals and collisions per episode across runs."""
    rounds = sorted({float(a) for r in runs for a in r["after_episode"]})
    out = []
    for after in rounds:
        picked = [{k: r[k][r["after_episode"] == after] for k in ("goals", "collision")} for r in runs]
        picked = [p for p in picked if len(p["goals"])]
        out.append(
            {
                "after_episode": int(after),
                "goals_per_episode": interval(p["goals"].mean() for p in picked),
                "collisions_per_episode": interval(p["collision"].mean() for p in picked),
            }
        )
    return out


def plot_fig4(
    runs: dict[str, list[dict[str, np.ndarray]]],
    out: Path,
    smooth_window: int = 20,
    greedy: dict[str, list[dict[str, np.ndarray]]] | None = None,
) -> Path:
    """Fig. 4: (a) violations per episode, moving average and cumulative average (the paper's "average violations
    count per episode"), (b) cumulative goals, (c) goal rate, (d) ε, (e) greedy evaluation's goals per episode."""
    fig, axes = plt.subplots(2, 3, figsize=(17, 8))
    panels = [
        ("violations", "(a) violations per episode", smooth_window),
        ("violations", "(a) violations per episode, cumulative average", 0),
        ("total_goals", "(b) total goals reached", 1),
        ("goal_rate", "(c) goal rate (cumulative)", 1),
        ("epsilon", "(d) ε", 1),
    ]
    for ax, (key, title, window) in zip(axes.flat, panels, strict=False):
        for method, method_runs in runs.items():
            if window == 0:
                series = [np.cumsum(r[key]) / np.arange(1, len(r[key]) + 1) for r in method_runs]
            elif key == "goal_rate":  # recomputed: a variant's rule may have read another goal rate
                series = [cumulative_goal_rate(r["goals"]) for r in method_runs]
            else:
                series = [smooth(r[key], window) for r in method_runs]
            mean, lo, hi = mean_ci(series)
            # Every panel's quantity is non-negative, and goal rate and ε are at most 1: clip the interval there.
            lo = np.maximum(lo, 0.0)
            if key in ("goal_rate", "epsilon"):
                hi = np.minimum(hi, 1.0)
            x = np.arange(1, len(mean) + 1)
            color = COLORS.get(method)
            ax.plot(x, mean, color=color, label=f"{LABELS.get(method, method)} (n={len(method_runs)})")
            ax.fill_between(x, lo, hi, color=color, alpha=0.2, lw=0)
        ax.set_title(title + (f", {window}-episode moving average" if window > 1 else ""))
        ax.set_xlabel("episode")
        ax.grid(alpha=0.3)
    ax = axes.flat[5]
    ax.set_title("(e) greedy evaluation (ε = 0): goals per episode")
    ax.set_xlabel("training episodes played")
    ax.grid(alpha=0.3)
    for method, method_runs in (greedy or {}).items():
        rounds = greedy_rounds(method_runs)
        after = [r["after_episode"] for r in rounds]
        stats = [r["goals_per_episode"] for r in rounds]
        means = np.array([s["mean"] for s in stats], dtype=float)
        # the 95 % interval as error bars (clipped at 0 goals); none with a single run
        lows = np.array([max(s["ci95"][0], 0.0) if s["ci95"] else m for s, m in zip(stats, means, strict=True)])
        highs = np.array([s["ci95"][1] if s["ci95"] else m for s, m in zip(stats, means, strict=True)])
        yerr = np.vstack([means - lows, highs - means])
        label = f"{LABELS.get(method, method)} (n={len(method_runs)})"
        ax.errorbar(after, means, yerr=yerr, fmt="o-", capsize=3, color=COLORS.get(method), label=label)
    if greedy:
        ax.legend(fontsize=8)
    else:
        ax.text(0.5, 0.5, "no greedy evaluation", ha="center", va="center", transform=ax.transAxes, color="grey")
    axes[0, 0].legend(fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def episodes_until(goal_rate: np.ndarray, threshold: float) -> float:
    above = np.nonzero(goal_rate > threshold)[0]
    return float(above[0] + 1) if len(above) else math.nan


def summary_table(runs: dict[str, list[dict[str, np.ndarray]]], threshold: float = 0.5) -> list[dict[str, str]]:
    rows = []
    for method, method_runs in runs.items():

        def stat(values: Iterable[float]) -> str:
            v = np.array(list(values), dtype=float)
            ok = v[~np.isnan(v)]
            if not len(ok):
                return "never"
            text = f"{ok.mean():.1f} ± {ok.std(ddof=1):.1f}" if len(ok) > 1 else f"{ok.mean():.1f}"
            return text + (f" ({len(ok)}/{len(v)} runs)" if len(ok) < len(v) else "")

        rows.append(
            {
                "method": LABELS.get(method, method),
                "runs": str(len(method_runs)),
                "episodes": str(min(len(r["episode"]) for r in method_runs)),
                "total goals": stat(r["total_goals"][-1] for r in method_runs),
                "mean violations / episode": stat(r["violations"].mean() for r in method_runs),
                f"episodes until goal rate > {threshold}": stat(
                    episodes_until(r["goal_rate"], threshold) for r in method_runs
                ),
                "final ε": stat(r["epsilon"][-1] for r in method_runs),
            }
        )
    return rows


def markdown_table(rows: list[dict[str, str]]) -> str:
    keys = list(rows[0])
    lines = ["| " + " | ".join(keys) + " |", "|" + "---|" * len(keys)]
    lines += ["| " + " | ".join(r[k] for k in keys) + " |" for r in rows]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description="Plot Fig. 4 panels and a summary table from run directories' metrics.csv.")
    p.add_argument("runs", nargs="+", help="run directories (or metrics CSV files); grouped by their 'method' column")
    p.add_argument("-o", "--out", required=True, help="output PNG")
    p.add_argument("--smooth", type=int, default=20, help="moving-average window of the violations panel")
    args = p.parse_args(argv)
    by_method: dict[str, list[dict[str, np.ndarray]]] = {}
    for run in args.runs:
        path = Path(run) / "metrics.csv" if Path(run).is_dir() else Path(run)
        try:
            metrics = read_metrics(path)
        except (OSError, ValueError) as exc:
            print(f"results: {path}: {exc}", file=sys.stderr)
            return 2
        by_method.setdefault(str(metrics["method"][0]), []).append(metrics)
    print(plot_fig4(by_method, Path(args.out), args.smooth))
    print(markdown_table(summary_table(by_method)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
