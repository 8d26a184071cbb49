import pytest

from tb_stage_sim.config import SimConfig, from_dict
from tb_stage_sim.world import load_world


@pytest.fixture(scope="session")
def maze():
    return load_world("maze_physical")


@pytest.fixture(scope="session")
def realistic():
    from slam_helpers import noise_profile

    return from_dict(SimConfig, noise_profile("realistic"))
