"""Time of one filter update (match + weight + resample + register) with 360-beam LDS-01 scans in maze_physical."""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_stage_sim.config import noise_profile
from tb_stage_sim.driver import MAZE_LOOP, WaypointFollower
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import load_world


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--particles", type=int, default=30)
    parser.add_argument("--updates", type=int, default=200)
    args = parser.parse_args()
    world = load_world("maze_physical")
    sim_config = noise_profile("stress")
    lidar = sim_config.lidar
    # Every scan is an update, so each timed call is a full one; the default TB3 bounds (20 x 20 m, 400 x 400).
    config = dataclasses.replace(
        SlamConfig(), particles=args.particles, linear_update=0.0, angular_update=0.0, temporal_update=0.0
    )
    sim = Simulator(world, sim_config, seed=0)
    slam = GridSlam(config, sensor=(lidar.mount_x, lidar.mount_y, 0.0), seed=0)
    follower = WaypointFollower(MAZE_LOOP, linear=0.15)
    seconds, resampled = [], 0
    while len(seconds) < args.updates + 5:
        o = sim.odom_pose
        beams = slam.beams(sim.scan(), lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)
        t0 = time.perf_counter()
        slam.process((o.x, o.y, o.yaw), sim.time, beams)
        seconds.append(time.perf_counter() - t0)
        resampled += bool(slam.last_report and slam.last_report.resampled)
        p = sim.pose
        if follower.done:
            follower = WaypointFollower(MAZE_LOOP, linear=0.15)
        sim.step(*follower.command(p.x, p.y, p.yaw))
    ms = 1000 * np.array(seconds[5:])  # the first calls compile the kernels
    print(f"{args.particles} particles, {len(ms)} updates, {resampled} resamplings")
    print(
        f"update_ms_median={np.median(ms):.1f} update_ms_p95={np.percentile(ms, 95):.1f} "
        f"particles={args.particles} beams=360 map_cells={slam.spec.width * slam.spec.height}"
    )


if __name__ == "__main__":
    main()
