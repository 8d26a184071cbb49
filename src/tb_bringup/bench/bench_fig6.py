#!/usr/bin/env python3
"""The Fig. 6 protocol in-process: 1 seed x both arms x N episodes (train, then the greedy evaluation), each arm a
process as `fig6 --jobs 2` runs them; simulator steps/s (drives home included), wall times, and the estimate for S
seeds with --jobs 2."""

from __future__ import annotations

import argparse
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from tb_bringup.assist_train import AssistRun, run_one
from tb_bringup.fig6 import LOCALIZATION, arm_takeover, build_map_inprocess
from tb_bringup.fig6_summary import ARMS


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--episodes", type=int, default=10, help="per arm (the protocol: 77)")
    parser.add_argument("--eval-episodes", type=int, default=20)
    parser.add_argument("--noise", default="gazebo")
    parser.add_argument("--map-source", default="saved", choices=("saved", "world"))
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--estimate-seeds", type=int, default=10, help="seeds of the estimated full run")
    parser.add_argument("--out", help="run directory (default: a temporary one)")
    args = parser.parse_args()
    out = Path(args.out or tempfile.mkdtemp(prefix="bench_fig6_"))
    t0 = time.perf_counter()
    map_yaml = build_map_inprocess(out, args.noise) if args.map_source == "saved" else None
    map_wall = time.perf_counter() - t0
    runs = {
        arm: AssistRun(
            seed=args.seed,
            episodes=args.episodes,
            takeover_distance=arm_takeover(arm),
            noise=args.noise,
            localization=LOCALIZATION[args.map_source],
            map_yaml=str(map_yaml or ""),
            eval_episodes=args.eval_episodes,
        )
        for arm in ARMS
    }
    t0 = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2) as pool:
        futures = {arm: pool.submit(run_one, run, out / arm / f"seed_{args.seed}") for arm, run in runs.items()}
        info = {arm: f.result() for arm, f in futures.items()}
    wall = time.perf_counter() - t0
    for arm, i in info.items():
        steps_per_s = i["sim_steps"] / i["train_wall"]
        print(
            f"{arm}: train {i['train_wall']:.0f} s for {i['train_steps']} training steps, {i['sim_steps']} simulator "
            f"steps ({steps_per_s:.0f}/s), greedy evaluation {i['eval_wall']:.0f} s"
        )
    sim_steps = sum(i["sim_steps"] for i in info.values())
    train_wall = sum(i["train_wall"] for i in info.values())
    # --jobs 2 keeps both cores busy with the next run as soon as one ends: S seeds take about S times this seed's
    # run time (both arms, training and evaluation) over 2
    run_wall = sum(i["train_wall"] + i["eval_wall"] for i in info.values())
    estimate = map_wall + args.estimate_seeds * run_wall / 2
    print(
        f"episodes={args.episodes} noise={args.noise} map_source={args.map_source} map_wall_s={map_wall:.0f} "
        f"pair_wall_s={wall:.0f} sim_steps_per_s={sim_steps / train_wall:.0f} "
        f"estimate_{args.estimate_seeds}_seeds_jobs2_min={estimate / 60:.0f}"
    )


if __name__ == "__main__":
    main()
