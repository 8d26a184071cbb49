"""Helpers shared by the simulator's unit tests."""

from tb_stage_sim.config import LidarConfig, SimConfig
from tb_stage_sim.world import parse_world


def make_world(**overrides):
    data = {"bounds": [-2.0, -2.0, 2.0, 2.0], "spawn": [0.0, 0.0, 0.0]}
    data.update(overrides)
    return parse_world(data, "inline.yaml")


def noiseless(**lidar) -> SimConfig:
    return SimConfig(lidar=LidarConfig(**lidar))
