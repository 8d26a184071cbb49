import pytest

from tb_stage_sim.world import load_world


@pytest.fixture
def arena():
    return load_world("arena_4x4")


@pytest.fixture
def maze():
    return load_world("maze_physical")
