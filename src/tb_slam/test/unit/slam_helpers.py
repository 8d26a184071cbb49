"""Shared helpers of the tb_slam unit tests."""

from __future__ import annotations

import numpy as np

from tb_slam import kernels
from tb_slam.grid import GridSpec
from tb_slam.scan import Beams, prepare
from tb_stage_sim.config import SimConfig
from tb_stage_sim.simulator import Pose2D, Simulator
from tb_stage_sim.world import World


def scan_at(world: World, pose: tuple[float, float, float], config: SimConfig | None = None, seed: int = 0) -> Beams:
    config = config or SimConfig()
    sim = Simulator(world, config, seed=seed)
    sim.teleport(Pose2D(*pose))
    lidar = config.lidar
    return prepare(sim.scan(), lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max - 0.01)


def sensor_of(config: SimConfig | None = None) -> np.ndarray:
    lidar = (config or SimConfig()).lidar
    return np.array([lidar.mount_x, lidar.mount_y, 0.0])


def map_from(world: World, poses, spec: GridSpec, max_urange: float = 3.0) -> np.ndarray:
    """A map built from noise-free scans at known poses."""
    cells = spec.empty_cells()
    sensor = sensor_of()
    for pose in poses:
        b = scan_at(world, pose)
        lx, ly, lth = kernels.laser_pose(*pose, *sensor)
        kernels.register_scan(
            cells, spec.origin_x, spec.origin_y, spec.resolution, lx, ly, lth, b.ranges, b.cos, b.sin, max_urange
        )
    return cells
