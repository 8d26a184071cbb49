"""Fig. 4 reproduced: static, scenario and dynamic ε × seeds in arena_4x4, in parallel local processes."""

from __future__ import annotations

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from tb_bringup.results import markdown_table, plot_fig4, read_metrics, summary_table
from tb_dql_agent.config import METHODS, default_config_path, load_config
from tb_stage_sim.config import default_sim_config_path


def run_one(config_path: str, sim_config_path: str, method: str, seed: int, episodes: int, out: str) -> str:
    from tb_bringup.train import build
    from tb_dql_agent.trainer import train
    from tb_stage_sim.config import load_sim_config

    config = load_config(config_path, {"run": {"seed": seed, "episodes": episodes}, "exploration": {"method": method}})
    sim_config = load_sim_config(sim_config_path)
    trainer = build(config, sim_config)
    started = time.monotonic()
    train(trainer, Path(out), resume=True)
    steps = trainer.metrics[-1].env_steps if trainer.metrics else 0
    return f"{method} seed {seed}: {steps} steps in {time.monotonic() - started:.0f} s"


def _complete(path: Path, episodes: int) -> bool:
    """A finished run is left alone, so the command can be run again to finish what an interruption left."""
    try:
        return len(read_metrics(path)["episode"]) >= episodes
    except (OSError, ValueError):
        return False


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--out", default="runs/fig4", help="one sub-directory per method and seed")
    p.add_argument("--methods", nargs="+", default=list(METHODS), choices=METHODS)
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--episodes", type=int, default=818)
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    p.add_argument("--config", default=str(default_config_path()))
    p.add_argument("--sim-config", default=str(default_sim_config_path()))
    p.add_argument("--plot-only", action="store_true", help="only plot the runs already in --out")
    args = p.parse_args(argv)
    out = Path(args.out)
    runs = [(m, s) for s in range(args.seeds) for m in args.methods]
    if not args.plot_only:
        todo = [(m, s) for m, s in runs if not _complete(out / f"{m}_s{s}" / "metrics.csv", args.episodes)]
        with ProcessPoolExecutor(max_workers=args.jobs) as pool:
            futures = [
                pool.submit(run_one, args.config, args.sim_config, m, s, args.episodes, str(out / f"{m}_s{s}"))
                for m, s in todo
            ]
            for f in as_completed(futures):
                print(f.result(), flush=True)
    by_method: dict = {}
    for m, s in runs:
        path = out / f"{m}_s{s}" / "metrics.csv"
        if not path.exists():
            continue
        try:
            metrics = read_metrics(path)
        except ValueError:
            continue
        if len(metrics["episode"]) < args.episodes:  # still running or stopped: left out of the figure
            print(f"fig4: {path} has {len(metrics['episode'])} of {args.episodes} episodes; left out", file=sys.stderr)
            continue
        by_method.setdefault(m, []).append(metrics)
    if not by_method:
        print(f"fig4: no metrics under {out}", file=sys.stderr)
        return 2
    png = plot_fig4(by_method, out / "fig4.png")
    table = markdown_table(summary_table(by_method))
    (out / "fig4_table.md").write_text(table + "\n")
    print(png)
    print(table)
    return 0


if __name__ == "__main__":
    sys.exit(main())
