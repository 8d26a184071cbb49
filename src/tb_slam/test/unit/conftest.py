import pytest

from tb_stage_sim.config import noise_profile
from tb_stage_sim.world import load_world


@pytest.fixture(scope="session")
def maze():
    return load_world("maze_physical")


@pytest.fixture(scope="session")
def stress():
    return noise_profile("stress")
