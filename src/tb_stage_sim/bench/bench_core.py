#!/usr/bin/env python3
"""Steps/s of one full simulator step (kinematics with collision substeps, 360-beam scan, noise on) on one core."""

from __future__ import annotations

import argparse
import math
import time

from tb_stage_sim.config import LidarConfig, OdometryNoiseConfig, SimConfig
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import load_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--world", default="maze_physical")
    parser.add_argument("--steps", type=int, default=50_000)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    config = SimConfig(
        lidar=LidarConfig(noise_std=0.015, noise_rel=0.01, no_return="zero"),
        odom_noise=OdometryNoiseConfig(linear=0.05, angular=0.08),
    )
    world = load_world(args.world)
    sim = Simulator(world, config, seed=0)
    sim.step(0.1, 0.0)
    sim.scan()  # compile the kernels before timing
    rates, scan_us = [], []
    for _ in range(args.repeats):
        sim.reset()
        t0 = time.perf_counter()
        for i in range(args.steps):
            result = sim.step(0.15, 1.5 * math.sin(i * 0.05))
            sim.scan()
            if result.collided:
                sim.reset()
        rates.append(args.steps / (time.perf_counter() - t0))
        t0 = time.perf_counter()
        for _ in range(10_000):
            sim.scan()
        scan_us.append((time.perf_counter() - t0) / 10_000 * 1e6)
    rates.sort()
    print(f"world={args.world} segments={len(world.segments)} circles={len(world.circles)} repeats={args.repeats}")
    print(f"steps_per_s_median={rates[len(rates) // 2]:.0f} steps_per_s_min={rates[0]:.0f} scan_us={min(scan_us):.1f}")


if __name__ == "__main__":
    main()
