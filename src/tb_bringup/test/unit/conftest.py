import pytest
from bringup_helpers import small_config

from tb_bringup.train import build
from tb_stage_sim.config import SimConfig, noise_profile
from tb_stage_sim.world import load_world


@pytest.fixture
def make_trainer():
    def make(learn=True, **sections):
        return build(small_config(**sections), SimConfig(), learn=learn)

    return make


@pytest.fixture(scope="session")
def maze():
    return load_world("maze_physical")


@pytest.fixture(scope="session")
def stress():
    return noise_profile("stress")
