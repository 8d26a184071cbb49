import numpy as np
import pytest
import torch

from tb_dql_agent.agent import DQNAgent
from tb_dql_agent.config import LearnerConfig
from tb_dql_agent.network import QNetwork


def test_network_is_fig2():
    net = QNetwork(364, 5)
    layers = [type(m).__name__ for m in net.body] + ["Linear"]
    assert layers == ["Linear", "ReLU", "Linear", "ReLU", "Dropout", "Linear"]
    assert net.input_layer.in_features == 364 and net.head.out_features == 5 and net.dropout.p == 0.2
    assert net(torch.zeros(3, 364)).shape == (3, 5)


def test_layer_names_keep_the_checkpoint_keys():
    net = QNetwork(364, 5)
    assert list(net.state_dict()) == [
        "body.0.weight",
        "body.0.bias",
        "body.2.weight",
        "body.2.bias",
        "head.weight",
        "head.bias",
    ]
    assert net.hidden_layer is net.body[2] and net.hidden_layer.out_features == 64


def test_acting_is_deterministic_in_eval_mode():
    agent = DQNAgent(LearnerConfig(), 364, 5, seed=0)
    obs = np.random.default_rng(0).random(364).astype(np.float32)
    assert len({agent.greedy(obs) for _ in range(20)}) == 1
    assert agent.act(obs, 1.0, np.random.default_rng(1)) in range(5)


def test_target_hard_sync_every_n_optimizer_steps():
    agent = DQNAgent(LearnerConfig(target_update=5), 4, 2, seed=0)
    batch = (
        np.ones((8, 4), np.float32),
        np.zeros(8, np.int64),
        np.ones(8, np.float32),
        np.ones((8, 4), np.float32),
        np.ones(8, np.float32),
    )
    for _ in range(4):
        agent.update(*batch)
    same = all(torch.equal(a, b) for a, b in zip(agent.q.parameters(), agent.target.parameters(), strict=True))
    assert not same
    agent.update(*batch)
    assert all(torch.equal(a, b) for a, b in zip(agent.q.parameters(), agent.target.parameters(), strict=True))


@pytest.mark.parametrize(
    "options", [{}, {"double_dqn": True}, {"dueling": True}, {"optimizer": "adam", "loss": "huber"}]
)
def test_learns_a_terminal_reward(options):
    cfg = LearnerConfig(target_update=20, learning_rate=1e-2, dropout=0.0, **options)
    agent = DQNAgent(cfg, 4, 2, seed=0)
    obs = np.random.default_rng(0).random((32, 4)).astype(np.float32)
    act = np.tile([0, 1], 16).astype(np.int64)
    rew = np.where(act == 0, 1.0, -1.0).astype(np.float32)
    for _ in range(300):
        agent.update(obs, act, rew, obs, np.ones(32, np.float32))
    with torch.no_grad():
        agent.q.eval()
        q = agent.q(torch.from_numpy(obs)).mean(dim=0)
    assert q[0].item() == pytest.approx(1.0, abs=0.15) and q[1].item() == pytest.approx(-1.0, abs=0.15)
