"""Analyse training runs from rosbags or the trainer's CSVs: per-episode tables, Fig. 4 and Fig. 6 plots, a summary.

    python -m tb_bringup.analyze runs/ros_dynamic_s0/run.bag runs/dyn_s0 --out out/analysis

Bags are read with the pure-Python `rosbags` library, so this runs without a ROS install. Inputs that cannot be
used are reported in one line each and the rest is still analysed; the exit code is 1 if any input failed.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from tb_bringup.bags import METRICS_TOPIC, BagError, read_episodes
from tb_bringup.results import markdown_table, mean_ci, plot_fig4, read_metrics, summary_table
from tb_dql_agent.metrics import FIELDS, OPTIONAL_FIELDS


def load_run(path: Path, topic: str = METRICS_TOPIC) -> tuple[dict[str, np.ndarray], list[str], list[dict]]:
    """(columns, warnings, rows) of one run: a bag, a metrics CSV, or a run directory holding metrics.csv."""
    if path.is_dir():
        path = path / "metrics.csv"
    if path.suffix == ".bag" or path.name.endswith(".bag.active"):
        rows, report = read_episodes(path, FIELDS, topic, OPTIONAL_FIELDS)
        if not rows:
            raise BagError(f"{path}: topic {topic} has no episodes")
        columns = {
            f: np.array([r[f] for r in rows], dtype=object if isinstance(rows[0][f], str) else float) for f in FIELDS
        }
        return columns, report.warnings, rows
    try:
        columns = read_metrics(path)
    except OSError as exc:
        raise BagError(f"{path}: cannot read: {exc.strerror or exc}") from None
    missing = [
        f for f in ("episode", "total_goals", "violations", "goal_rate", "epsilon", "method") if f not in columns
    ]
    if missing:
        raise BagError(f"{path}: metrics CSV lacks column(s) {missing}")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))  # as written, so a CSV passes through unchanged
    return columns, [], rows


def arm_of(columns: dict[str, np.ndarray]) -> str:
    """Runs are grouped by exploration method, and by whether the DWA arbiter drove any step (Fig. 6's two arms)."""
    assisted = "assisted_steps" in columns and float(np.sum(columns["assisted_steps"].astype(float))) > 0
    return str(columns["method"][0]) + (" + DWA" if assisted else "")


def plot_fig6(runs: dict[str, list[dict[str, np.ndarray]]], out: Path) -> Path:
    """Fig. 6: cumulative goals per episode per arm, with collisions, DWA-driven steps and the goals reached on them
    per episode."""
    fig, axes = plt.subplots(1, 5, figsize=(23, 4))
    panels = [
        ("total_goals", "cumulative goals"),
        ("collision", "collisions per episode"),
        ("takeovers", "DWA takeovers per episode"),
        ("assisted_steps", "DWA steps per episode"),
        ("assisted_goals", "goals reached on DWA steps per episode"),
    ]
    for ax, (key, title) in zip(axes, panels, strict=True):
        for arm, arm_runs in runs.items():
            series = [r[key].astype(float) if key in r else np.zeros(len(r["episode"])) for r in arm_runs]
            mean, lo, hi = mean_ci(series)
            x = np.arange(1, len(mean) + 1)
            line = ax.plot(x, mean, label=f"{arm} (n={len(arm_runs)})")[0]
            top = 1.0 if key == "collision" else np.inf  # a 0/1 per episode: the interval is clipped to [0, 1]
            ax.fill_between(x, np.maximum(lo, 0.0), np.minimum(hi, top), color=line.get_color(), alpha=0.2, lw=0)
        ax.set_title(title)
        ax.set_xlabel("episode")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=8)
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out


def write_rows(rows: list[dict], path: Path) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("inputs", nargs="+", help="bags (.bag, .bag.active), metrics CSVs or run directories")
    p.add_argument("-o", "--out", required=True, help="output directory")
    p.add_argument("--topic", default=METRICS_TOPIC, help="the tb_msgs/EpisodeMetrics topic in bags")
    args = p.parse_args(argv)
    out = Path(args.out)
    by_arm: dict[str, list[dict[str, np.ndarray]]] = {}
    failed = 0
    for i, name in enumerate(args.inputs):
        path = Path(name)
        try:
            columns, warnings, rows = load_run(path, args.topic)
        except (BagError, ValueError) as exc:
            print(f"analyze: {exc}", file=sys.stderr)
            failed += 1
            continue
        for w in warnings:
            print(f"analyze: warning: {w}", file=sys.stderr)
        stem = path.name.replace(".bag.active", "").replace(".bag", "").replace(".csv", "") or "run"
        table = write_rows(rows, out / f"{i:02d}_{stem}_episodes.csv")
        by_arm.setdefault(arm_of(columns), []).append(columns)
        print(f"{path}: {len(rows)} episodes -> {table}")
    if not by_arm:
        print("analyze: nothing to analyse", file=sys.stderr)
        return 2
    print(plot_fig4(by_arm, out / "fig4.png"))
    print(plot_fig6(by_arm, out / "fig6.png"))
    print(markdown_table(summary_table(by_arm)))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
