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


def plot_fig4(runs: dict[str, list[dict[str, np.ndarray]]], out: Path, smooth_window: int = 20) -> Path:
    """Fig. 4: (a) violations per episode, (b) cumulative goals, (c) goal rate, (d) ε."""
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    panels = [
        ("violations", "(a) violations per episode", smooth_window),
        ("total_goals", "(b) total goals reached", 1),
        ("goal_rate", "(c) goal rate", 1),
        ("epsilon", "(d) ε", 1),
    ]
    for ax, (key, title, window) in zip(axes.flat, panels, strict=True):
        for method, method_runs in runs.items():
            mean, lo, hi = mean_ci([smooth(r[key], window) for r in method_runs])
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
