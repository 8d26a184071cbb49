"""Drive the simulator core along a waypoint tour and run the filter on it: the in-process twin of mapping.launch,
used by benchmarks and tests (no ROS)."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from tb_common.se2 import compose_array
from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_stage_sim.config import SimConfig
from tb_stage_sim.driver import WaypointFollower
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import World


@dataclass
class MappingRun:
    slam: GridSlam
    truth: np.ndarray  # (T, 3) world-frame poses at each scan
    odom: np.ndarray  # (T, 3) raw odometry
    estimate: np.ndarray  # (T, 3) map -> odom (+) odom, what a tf consumer sees at each scan
    update_seconds: list[float]


def run_tour(
    world: World,
    waypoints: list[tuple[float, float]],
    slam_config: SlamConfig,
    sim_config: SimConfig,
    seed: int = 0,
    max_steps: int = 4000,
    linear: float = 0.15,
    no_return: str | None = None,
) -> MappingRun:
    sim = Simulator(world, sim_config, seed=seed)
    lidar = sim_config.lidar
    mount = (lidar.mount_x, lidar.mount_y, 0.0)
    slam = GridSlam(slam_config, sensor=mount, seed=seed)
    follower = WaypointFollower(waypoints, linear=linear)
    truth, odom, estimate, seconds = [], [], [], []
    for _ in range(max_steps):
        ranges = sim.scan()
        o = sim.odom_pose
        odom_pose = np.array([o.x, o.y, o.yaw])
        beams = slam.beams(ranges, lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)
        t0 = time.perf_counter()
        if slam.process(odom_pose, sim.time, beams) and slam.updates > 1:
            seconds.append(time.perf_counter() - t0)
        p = sim.pose
        truth.append((p.x, p.y, p.yaw))
        odom.append(odom_pose)
        estimate.append(compose_array(slam.map_to_odom(), odom_pose))
        if follower.done:
            break
        v, w = follower.command(p.x, p.y, p.yaw)  # steered on ground truth: the same path for every seed
        sim.step(v, w)
    return MappingRun(slam, np.array(truth), np.array(odom), np.array(estimate), seconds)
