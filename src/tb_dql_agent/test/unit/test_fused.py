import dataclasses
import io

import numpy as np
import pytest
import torch

from tb_dql_agent.agent import DQNAgent
from tb_dql_agent.config import LearnerConfig


def _batch(rng, n=64, dim=364):
    return (
        rng.random((n, dim), dtype=np.float32),
        rng.integers(0, 5, n),
        rng.normal(size=n).astype(np.float32),
        rng.random((n, dim), dtype=np.float32),
        (rng.random(n) < 0.1).astype(np.float32),
    )


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"loss": "huber"},
        {"double_dqn": True},
        {"dropout": 0.0},
        {"target_update": 3},
        {"robotis": True, "target_update": 4},
        {"robotis": True, "loss": "huber", "double_dqn": True},
    ],
)
def test_fused_update_equals_autograd(changes):
    """Same seed, same batches: the hand-written update and autograd + torch.optim end in the same weights and
    optimizer state, and the loss values agree."""
    config = dataclasses.replace(LearnerConfig(), **changes)
    fused = DQNAgent(config, 364, 5, seed=3)
    plain = DQNAgent(dataclasses.replace(config, fused=False), 364, 5, seed=3)
    assert fused.fused is not None and plain.fused is None
    rng_a, rng_b = np.random.default_rng(0), np.random.default_rng(0)
    losses_a = [fused.update(*_batch(rng_a)) for _ in range(10)]
    # the dropout masks come from each agent's own generator, seeded alike, in both paths
    losses_b = [plain.update(*_batch(rng_b)) for _ in range(10)]
    np.testing.assert_allclose(losses_a, losses_b, rtol=1e-5)
    # numpy's OpenBLAS and torch's kernels round apart by CPU: 10 RMSprop steps (a division by the root of a running
    # square) leave them up to ~2e-7 apart on an AVX2 EPYC, ~1e-7 on an AVX-512 Xeon
    for a, b in zip(fused.q.parameters(), plain.q.parameters(), strict=True):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=5e-7)
    for a, b in zip(fused.target.parameters(), plain.target.parameters(), strict=True):
        torch.testing.assert_close(a, b, rtol=1e-5, atol=5e-7)
    sa, sb = fused.optimizer.state_dict()["state"], plain.optimizer.state_dict()["state"]
    assert sa.keys() == sb.keys()
    for k in sa:
        assert float(sa[k]["step"]) == float(sb[k]["step"]) == 10
        torch.testing.assert_close(sa[k]["square_avg"], sb[k]["square_avg"], rtol=1e-5, atol=1e-12)
    obs = np.random.default_rng(5).random(364, dtype=np.float32)
    assert fused.greedy(obs) == plain.greedy(obs)


def test_configurations_the_fused_path_does_not_cover_use_autograd():
    assert DQNAgent(dataclasses.replace(LearnerConfig(), dueling=True), 8, 5).fused is None
    assert DQNAgent(dataclasses.replace(LearnerConfig(), optimizer="adam", loss="huber"), 8, 5).fused is None


def test_checkpoint_written_by_one_path_resumes_in_the_other():
    rng = np.random.default_rng(1)
    fused = DQNAgent(LearnerConfig(), 364, 5, seed=0)
    for _ in range(3):
        fused.update(*_batch(rng))
    plain = DQNAgent(dataclasses.replace(LearnerConfig(), fused=False), 364, 5, seed=9)
    buffer = io.BytesIO()
    torch.save(fused.state_dict(), buffer)
    buffer.seek(0)
    plain.load_state_dict(torch.load(buffer, weights_only=True))
    batch = _batch(rng)
    plain.dropout_generator.set_state(fused.dropout_generator.get_state())  # the trainer's checkpoint has it
    a = fused.update(*batch)
    b = plain.update(*batch)
    assert np.isclose(a, b, rtol=1e-5)
    for x, y in zip(fused.q.parameters(), plain.q.parameters(), strict=True):
        torch.testing.assert_close(x, y, rtol=1e-5, atol=1e-7)
