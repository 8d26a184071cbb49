import dataclasses
import io

import numpy as np
import pytest
import torch

from tb_common.config import ConfigError
from tb_dql_agent import fused as fused_module
from tb_dql_agent.agent import DQNAgent
from tb_dql_agent.config import LearnerConfig, default_config_path, load_config
from tb_dql_agent.network import QNetwork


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
        {"products": "numpy"},
        {"products": "torch"},
        {"products": "torch", "robotis": True, "target_update": 4},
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


def test_an_unknown_products_library_is_one_error_naming_the_field():
    with pytest.raises(
        ConfigError,
        match=r"field 'learner.products': expected one of \('openblas-haswell', 'openblas-skylakex', 'numpy', "
        r"'torch'\), got 'mkl'",
    ):
        load_config(default_config_path(), {"learner": {"products": "mkl"}})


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


def _rmsprop_in_numpy_passes(rule, p, square, grad):
    """The step as nine numpy passes over the arrays: what the one-pass kernel must round alike."""
    alpha = np.float32(rule.alpha)
    square *= alpha
    tmp = grad * (np.float32(1.0) - alpha)
    tmp *= grad
    square += tmp
    tmp = np.sqrt(square)
    tmp += np.float32(rule.eps)
    p -= (grad * np.float32(rule.lr)) / tmp


@pytest.mark.parametrize("first", [True, False])
def test_the_one_pass_rmsprop_rounds_as_numpy_passes(first):
    """Bit for bit, over the magnitudes an update sees, the first step (square_avg 0) included."""
    rng = np.random.default_rng(7)
    shape = (3, 27_845)  # three networks' flat rows
    p = rng.normal(scale=0.1, size=shape).astype(np.float32)
    square = np.zeros(shape, np.float32) if first else rng.random(shape, dtype=np.float32) * np.float32(1e-3)
    grad = (rng.normal(size=shape) * 10.0 ** rng.integers(-9, 1, size=shape)).astype(np.float32)
    rule = fused_module.UpdateRule(0.99, False, False, False, alpha=0.9, eps=1e-6, lr=2.525e-4)
    want_p, want_square = p.copy(), square.copy()
    _rmsprop_in_numpy_passes(rule, want_p, want_square, grad.copy())
    fused_module._rmsprop(rule, p, square, grad)
    assert np.array_equal(square, want_square)
    assert np.array_equal(p, want_p)


def _td_update_in_numpy_ops(rule, layout, q, target, square, batch, mask, online):
    """The update as numpy's operations one by one (the kernels' reference): forward, TD target, loss, backward,
    then the RMSprop step; returns the losses and the gradients. The products are the rule's library's, each a
    separate call."""
    t, bias = (lambda a: np.swapaxes(a, -1, -2)), (lambda b: b[:, None, :])
    product = fused_module.products(rule)

    def mm(a, b):
        out = np.empty((*a.shape[:-1], b.shape[-1]), dtype=np.float32)
        product(a, b, out)
        return out

    def forward(layers, x):  # the acting path's forward pass (fused.forward), with the rule's products
        w1, b1, w2, b2, w3, b3 = layers
        h = np.maximum(mm(x, t(w1)) + bias(b1), 0.0)
        h = np.maximum(mm(h, t(w2)) + bias(b2), 0.0)
        return mm(h, t(w3)) + bias(b3)

    obs, action, reward, next_obs, done = batch
    q_layers, target_layers = layout.views(q), layout.views(target)
    next_values = forward(target_layers, next_obs)
    if online.any():
        next_values = np.where(online[:, None, None], forward(q_layers, next_obs), next_values)
    if rule.double_dqn:
        best = forward(q_layers, next_obs).argmax(axis=-1)
        next_q = np.take_along_axis(next_values, best[..., None], -1)[..., 0]
    else:
        next_q = next_values.max(axis=-1)
    wanted_q = reward + np.float32(rule.gamma) * (np.float32(1.0) - done) * next_q
    w1, b1, w2, b2, w3, b3 = q_layers
    z1 = mm(obs, t(w1)) + bias(b1)
    h1 = np.maximum(z1, 0.0)
    z2 = mm(h1, t(w2)) + bias(b2)
    h2 = np.maximum(z2, 0.0)
    if mask is not None:
        h2 *= mask
    q_values = mm(h2, t(w3)) + bias(b3)
    chosen = action[..., None]
    if rule.all_outputs:
        wanted = forward(q_layers, obs)
        np.put_along_axis(wanted, chosen, wanted_q[..., None], -1)
        error = q_values - wanted
    else:
        error = np.take_along_axis(q_values, chosen, -1)[..., 0] - wanted_q
    n = error[0].size
    axes = tuple(range(1, error.ndim))
    if rule.huber:
        absolute = np.abs(error)
        losses = np.where(absolute < 1.0, 0.5 * error * error, absolute - 0.5).mean(axis=axes)
        g = np.clip(error, -1.0, 1.0) / np.float32(n)
    else:
        losses = np.array([float(e @ e) / n for e in error.reshape(error.shape[0], -1)])
        g = error * np.float32(2.0 / n)
    if rule.all_outputs:
        dq = g
    else:
        dq = np.zeros_like(q_values)
        np.put_along_axis(dq, chosen, g[..., None], -1)
    dz2 = mm(dq, w3)
    dz2 *= z2 > 0
    if mask is not None:
        dz2 *= mask
    dz1 = mm(dz2, w2)
    dz1 *= z1 > 0
    grad = np.empty_like(q)
    gw1, gb1, gw2, gb2, gw3, gb3 = layout.views(grad)
    product(np.ascontiguousarray(t(dz1)), obs, gw1)
    dz1.sum(1, out=gb1)
    product(t(dz2), h1, gw2)
    dz2.sum(1, out=gb2)
    product(t(dq), h2, gw3)
    dq.sum(1, out=gb3)
    _rmsprop_in_numpy_passes(rule, q, square, grad)
    return losses, grad


def _networks(members, seed):
    torch.manual_seed(seed)
    nets = []
    for _ in range(members):
        q, target = QNetwork(364, 5), QNetwork(364, 5)
        nets.append((q, target, torch.optim.RMSprop(q.parameters(), lr=2.5e-4, alpha=0.9, eps=1e-6)))
    return fused_module.FlatNetworks(nets)


@pytest.mark.parametrize("members", [1, 3])
@pytest.mark.parametrize(
    "rule",
    [
        {},
        {"huber": False},
        {"double_dqn": True},
        {"all_outputs": True, "huber": False},
        {"all_outputs": True, "double_dqn": True},
    ],
)
@pytest.mark.parametrize("dropout", [True, False])
@pytest.mark.parametrize("online", ["none", "some"])
@pytest.mark.parametrize("products", ["openblas-haswell", "numpy", "torch"])
def test_the_compiled_update_rounds_as_numpy_operations(members, rule, dropout, online, products):
    """Bit for bit: weights, RMSprop state, gradients and losses over 5 steps, errors beyond the Huber clip
    included, with every option the rule has, for one network and for a population's stacked rows."""
    rule = fused_module.UpdateRule(
        **{
            **dict(gamma=0.99, huber=True, double_dqn=False, all_outputs=False, alpha=0.9, eps=1e-6, lr=2.5e-4),
            "products": products,
            **rule,
        }
    )
    a, b = _networks(members, 4), _networks(members, 4)
    rng = np.random.default_rng(members)
    scratch = fused_module.Scratch()
    bootstrap = np.zeros(members, bool) if online == "none" else np.arange(members) % 2 == 0
    for _ in range(5):
        obs, action, reward, next_obs, done = _batch(rng, n=64 * members)
        batch = tuple(x.reshape(members, 64, *x.shape[1:]) for x in (obs, action, reward * 5, next_obs, done))
        mask = ((rng.random((members, 64, 64)) < 0.8) / np.float32(0.8)).astype(np.float32) if dropout else None
        want_losses, want_grad = _td_update_in_numpy_ops(
            rule, a.layout, a.q, a.target, a.square, batch, mask, bootstrap
        )
        losses = fused_module.td_update(rule, b.layout, b.q, b.target, b.square, batch, mask, bootstrap, scratch)
        assert np.array_equal(losses, want_losses)
        assert np.array_equal(scratch.grad, want_grad)
        assert np.array_equal(b.q, a.q) and np.array_equal(b.square, a.square)


def _at_offset(a, floats):
    """A copy of a that starts `floats` float32s past a 64-byte boundary."""
    buffer = np.empty(a.size + 32, np.float32)
    start = (-buffer.ctypes.data // 4) % 16 + floats
    copy = buffer[start : start + a.size].reshape(a.shape)
    copy[...] = a
    return copy


@pytest.mark.parametrize(("a_shape", "b_shape"), [((3, 64, 364), (3, 364, 64)), ((3, 64, 64), (3, 64, 364))])
@pytest.mark.parametrize("products", ["openblas-haswell", "torch"])
def test_the_products_do_not_depend_on_where_the_operands_lie(a_shape, b_shape, products):
    """A population member's batch and a run alone's lie at other addresses: the BLAS must give the same bits
    whatever the operands' alignment, as a run's reproducibility and test_population rely on."""
    matmul = fused_module.products(fused_module.UpdateRule(0.99, False, False, False, 0.9, 1e-6, 1e-3, products))
    rng = np.random.default_rng(2)
    a, b = rng.standard_normal(a_shape, dtype=np.float32), rng.standard_normal(b_shape, dtype=np.float32)
    want = np.empty((a_shape[0], a_shape[1], b_shape[2]), np.float32)
    matmul(_at_offset(a, 0), _at_offset(b, 0), want)
    for offset in (1, 3, 5, 8, 13):
        out = _at_offset(np.zeros_like(want), offset % 4)
        matmul(_at_offset(a, offset), _at_offset(b, 15 - offset), out)
        assert np.array_equal(out, want), offset


def test_the_rmsprop_step_refuses_a_strided_array():
    """A non-contiguous row would be stepped in a copy and the step lost: refused, naming the array."""
    rule = fused_module.UpdateRule(0.99, False, False, False, alpha=0.9, eps=1e-6, lr=1e-3)
    p = np.zeros((4, 10), np.float32)
    with pytest.raises(ValueError, match="parameters must be one contiguous"):
        fused_module._rmsprop(rule, p[:, ::2], np.zeros((4, 5), np.float32), np.ones((4, 5), np.float32))


def test_the_compiled_update_refuses_what_its_member_loop_would_misread():
    """The one compiled call reads the flat rows and the batch at addresses: a strided parameter array (whose step
    would be lost) or batch (whose rows would be misread) is refused, naming it, and nothing is stepped."""
    rule = fused_module.UpdateRule(0.99, False, False, False, 0.9, 1e-6, 1e-3, products="openblas-haswell")
    nets = _networks(2, 0)
    obs, action, reward, next_obs, done = _batch(np.random.default_rng(0), n=128)
    batch = tuple(x.reshape(2, 64, *x.shape[1:]) for x in (obs, action, reward, next_obs, done))
    before = nets.q.copy()
    strided = np.empty((2, 64, 728), np.float32)[..., ::2]
    strided[...] = batch[0]
    with pytest.raises(ValueError, match=r"obs must be a contiguous float32 \(K, B, D\) array"):
        fused_module.td_update(
            rule, nets.layout, nets.q, nets.target, nets.square, (strided, *batch[1:]), None, np.zeros(2, bool)
        )
    wide = np.zeros((2, 2 * nets.layout.size), np.float32)
    with pytest.raises(ValueError, match="parameters must be one contiguous"):
        fused_module.td_update(
            rule, nets.layout, wide[:, ::2], nets.target, nets.square, batch, None, np.zeros(2, bool)
        )
    assert np.array_equal(nets.q, before)
