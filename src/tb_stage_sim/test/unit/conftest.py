import pytest

from tb_stage_sim.config import LidarConfig, SimConfig
from tb_stage_sim.world import load_world, parse_world


@pytest.fixture
def arena():
    return load_world("arena_4x4")


@pytest.fixture
def maze():
    return load_world("maze_physical")


def make_world(**overrides):
    data = {"bounds": [-2.0, -2.0, 2.0, 2.0], "spawn": [0.0, 0.0, 0.0]}
    data.update(overrides)
    return parse_world(data, "inline.yaml")


def noiseless(**lidar) -> SimConfig:
    return SimConfig(lidar=LidarConfig(**lidar))
