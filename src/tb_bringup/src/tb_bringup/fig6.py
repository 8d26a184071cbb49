"""Fig. 6 reproduced in simulation: DQL behind the DWA arbiter vs DQL alone in maze_physical, through the ROS graph.

    python -m tb_bringup.fig6 --out runs/fig6 --seeds 5

The physical experiment's protocol (§5): a map is built first with tb_slam (mapping.launch, with the chosen LiDAR and
odometry noise profile, `stress` by default), then each run trains from scratch for 77 episodes on that map,
localizing with tb_slam, in lockstep with the simulator: simulator + map server + SLAM (localization) + DWA arbiter +
agent, every one a real node. Both arms are reset by the arbiter's drive-home action; when a drive home fails the
simulator's reset service teleports the robot (counted in each run's resets.json and in the table). The DQL-alone arm
runs the same graph with the takeover distance at 0, so only the takeover differs. Each run gets its own ROS master;
finished runs are left alone.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from pathlib import Path

import numpy as np

from tb_bringup.analyze import plot_fig6
from tb_bringup.results import markdown_table, mean_ci, read_metrics
from tb_dql_agent.config import METHODS
from tb_stage_sim.config import noise_profiles

ARMS = {"dwa": ("DQL + DWA", 0.17), "alone": ("DQL alone", 0.0)}
PAPER = {"DQL + DWA": 28, "DQL alone": 2}  # Fig. 6: cumulative goals after 77 episodes on the robot


def roslaunch(args: list[str], port: int, log: Path, timeout: float) -> int:
    """One roslaunch with its own master on `port` (runs in parallel never share a graph)."""
    env = {
        **os.environ,
        "ROS_MASTER_URI": f"http://127.0.0.1:{port}",
        "ROS_LOG_DIR": str(log.parent / "ros_log"),
    }
    log.parent.mkdir(parents=True, exist_ok=True)
    with open(log, "w") as f:
        proc = subprocess.Popen(["roslaunch", "-p", str(port), *args], stdout=f, stderr=subprocess.STDOUT, env=env)
        try:
            return proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            proc.terminate()
            try:
                proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
            return -1


def episodes_done(run: Path) -> int:
    try:
        return len(read_metrics(run / "metrics.csv")["episode"])
    except (OSError, ValueError):
        return 0


def build_map(out: Path, port: int, seed: int, timeout: float) -> Path:
    base = out / "map" / "maze"
    if not base.with_suffix(".yaml").exists():
        code = roslaunch(
            ["tb_slam", "mapping.launch", f"save:={base}", "real_time_factor:=4", f"seed:={seed}"],
            port,
            out / "map" / "mapping.log",
            timeout,
        )
        if code != 0 or not base.with_suffix(".yaml").exists():
            raise RuntimeError(f"mapping failed (exit {code}): see {out / 'map' / 'mapping.log'}")
    return base.with_suffix(".yaml")


def run_arm(args: argparse.Namespace, arm: str, seed: int, map_yaml: Path | None, port: int) -> str:
    run = Path(args.out) / f"{arm}_s{seed}"
    launch = [
        "tb_dwa_assist",
        "assist.launch",
        "world:=maze_physical",
        f"noise:={args.noise}",
        f"seed:={seed}",
        f"method:={args.method}",
        f"episodes:={args.episodes}",
        f"out:={run}",
        f"takeover_distance:={ARMS[arm][1]}",
        f"map_source:={args.map_source}",
        f"overrides:={args.overrides}",
        "resume:=true",
    ]
    if map_yaml is not None:
        launch.append(f"map:={map_yaml}")
    if args.record:
        launch.append("record:=true")
    started = time.monotonic()
    code = roslaunch(launch, port, run / "launch.log", args.timeout)
    done = episodes_done(run)
    status = "ok" if done >= args.episodes else f"incomplete (exit {code}, see {run / 'launch.log'})"
    return f"{ARMS[arm][0]} seed {seed}: {done} episodes in {time.monotonic() - started:.0f} s, {status}"


def table(by_arm: dict[str, list[dict[str, np.ndarray]]], resets: dict[str, list[dict]]) -> str:
    def stat(values) -> str:
        v = [np.array([x], dtype=float) for x in values]
        mean, lo, hi = mean_ci(v)
        return f"{mean[0]:.1f} [{lo[0]:.1f}, {hi[0]:.1f}]" if len(v) > 1 else f"{mean[0]:.1f}"

    rows = []
    for arm, runs in by_arm.items():
        n = min(len(r["episode"]) for r in runs)
        failed = sum(r["failed"] for r in resets.get(arm, []))
        total = sum(r["drive_home"] for r in resets.get(arm, []))
        rows.append(
            {
                "arm": arm,
                "runs": str(len(runs)),
                "episodes": str(n),
                "cumulative goals (mean [95% CI])": stat(r["total_goals"][n - 1] for r in runs),
                "paper (robot)": str(PAPER.get(arm, "")),
                "collisions": stat(r["collision"][:n].sum() for r in runs),
                "takeovers / episode": stat(r["takeovers"][:n].mean() for r in runs),
                "DWA steps / episode": stat(r["assisted_steps"][:n].mean() for r in runs),
                "goals on DWA steps": stat(r["assisted_goals"][:n].sum() for r in runs),
                "steps / episode": stat(r["steps"][:n].mean() for r in runs),
                "drive-home resets failed → teleport": f"{failed} of {total}",
            }
        )
    return markdown_table(rows)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", default="runs/fig6", help="map/, one sub-directory per arm and seed, fig6.png, table")
    p.add_argument("--seeds", type=int, default=5)
    p.add_argument("--episodes", type=int, default=77, help="the paper's physical run: 77")
    p.add_argument("--arms", nargs="+", default=list(ARMS), choices=list(ARMS))
    p.add_argument("--method", default="dynamic", choices=METHODS)
    p.add_argument(
        "--map-source",
        default="saved",
        choices=("saved", "slam", "world"),
        help="saved: map built first, then localization (default); slam: live SLAM; world: ground-truth raster",
    )
    p.add_argument("--map", help="an existing map YAML for --map-source saved (default: build OUT/map/maze.yaml)")
    p.add_argument("--noise", default="stress", choices=noise_profiles())
    p.add_argument("--jobs", type=int, default=2, help="runs in parallel (each is a whole ROS graph)")
    p.add_argument("--port", type=int, default=11411, help="first ROS master port; job k uses port + k")
    p.add_argument("--timeout", type=float, default=4 * 3600.0, help="wall seconds per run")
    p.add_argument("--overrides", default="{}", help="YAML mapping merged over the training config")
    p.add_argument("--record", action="store_true", help="record a bag of every run")
    p.add_argument("--plot-only", action="store_true")
    args = p.parse_args(argv)
    out = Path(args.out).resolve()
    args.out = str(out)
    runs = [(arm, s) for s in range(args.seeds) for arm in args.arms]
    if not args.plot_only:
        map_yaml = None
        if args.map_source == "saved":
            try:
                map_yaml = Path(args.map).resolve() if args.map else build_map(out, args.port, 0, 600.0)
            except RuntimeError as exc:
                print(f"fig6: {exc}", file=sys.stderr)
                return 2
            print(f"fig6: map {map_yaml}", flush=True)
        todo = [(arm, s) for arm, s in runs if episodes_done(out / f"{arm}_s{s}") < args.episodes]
        ports = iter(range(args.port, args.port + len(todo) + 1))
        with ThreadPoolExecutor(max_workers=args.jobs) as pool:
            futures = [pool.submit(run_arm, args, arm, s, map_yaml, next(ports)) for arm, s in todo]
            for f in as_completed(futures):
                print(f.result(), flush=True)
    by_arm: dict[str, list[dict[str, np.ndarray]]] = {}
    resets: dict[str, list[dict]] = {}
    for arm, s in runs:
        run = out / f"{arm}_s{s}"
        if episodes_done(run) < args.episodes:
            print(f"fig6: {run} has {episodes_done(run)} of {args.episodes} episodes; left out", file=sys.stderr)
            continue
        label = ARMS[arm][0]
        by_arm.setdefault(label, []).append(read_metrics(run / "metrics.csv"))
        if (run / "resets.json").exists():
            resets.setdefault(label, []).append(json.loads((run / "resets.json").read_text()))
    if not by_arm:
        print(f"fig6: no finished runs under {out}", file=sys.stderr)
        return 2
    png = plot_fig6(by_arm, out / "fig6.png")
    text = table(by_arm, resets)
    (out / "fig6_table.md").write_text(text + "\n")
    print(png)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
