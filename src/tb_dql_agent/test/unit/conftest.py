import pytest
from agent_helpers import small_config

from tb_dql_agent.train import build
from tb_stage_sim.config import SimConfig


@pytest.fixture
def make_trainer():
    def make(learn=True, **sections):
        return build(small_config(**sections), SimConfig(), learn=learn)

    return make
