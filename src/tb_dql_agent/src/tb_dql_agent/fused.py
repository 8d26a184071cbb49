"""The DQN update of the default learner (Fig. 2 network, RMSprop) written out with hand-derived gradients, for
one network or for K networks at once (population training).

At batch 64 with 64 hidden units every tensor op takes microseconds, so autograd's graph, nn.Module dispatch,
torch.optim's bookkeeping and even torch's per-op dispatch cost more than the arithmetic. This is the same
computation on views of the torch tensors: forward, TD target, backward through the three layers and dropout. The
matrix products are BLAS calls on the same memory (`learner.products`: an OpenBLAS with named kernels, openblas.py,
numpy's or torch's); everything between them, and RMSprop, is a few compiled passes (numba) that round each
operation as numpy's operations one by one would, with none of their per-call cost. It reads and writes the very
parameters and the optimizer's state (`square_avg`, `step`) that the autograd path uses, so checkpoints, resume and
the target sync do not know which path ran.

The K networks of `td_update` live in flat (K, P) arrays (`FlatNetworks`), every torch parameter and RMSprop
state tensor a view of its row, so that RMSprop is one pass over all parameters of all networks instead of
five operations per tensor. One agent is K = 1; a population member's step is the single run's step, since either
stacked product (openblas.matmul, numpy's matmul, torch's bmm) runs the same BLAS product for each member.

With the workspace's OpenBLAS (openblas.py) the whole update is one compiled call: each member's products, as the
sgemm calls openblas.matmul would make, the passes between them and its RMSprop step, one member after the other
(`_member_steps`). numpy's and torch's products are Python calls, so with them the update is the same operations
called one by one from Python over all K members at once.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import torch
from numba import njit
from torch import nn

from tb_dql_agent import openblas
from tb_dql_agent.dropout import MaskGenerator
from tb_dql_agent.network import QNetwork

Layers = Sequence[np.ndarray]  # w1, b1, w2, b2, w3, b3 (torch's Linear layout: weight (out, in))


def one_blas_thread() -> None:
    """numpy's BLAS on one thread in this process. OpenBLAS splits a product over its threads in a way that rounds
    differently (a run with OPENBLAS_NUM_THREADS=2 parts from the same seed with 1 within a few episodes), so a
    run's numbers would depend on the machine's cores and the caller's environment; two threads are not faster
    at these sizes (docs/benchmarks.md)."""
    from threadpoolctl import threadpool_limits

    threadpool_limits(1, user_api="blas")


def supports(network: QNetwork, optimizer: torch.optim.Optimizer) -> bool:
    """The fused path covers the plain head with RMSprop as the agent configures it (no momentum, not centred)."""
    if network.dueling or not isinstance(optimizer, torch.optim.RMSprop):
        return False
    group = optimizer.param_groups[0]
    return (
        len(optimizer.param_groups) == 1
        and group["momentum"] == 0
        and not group["centered"]
        and not (group["weight_decay"])
    )


def linear_layers(network: QNetwork) -> list[nn.Linear]:
    return [network.input_layer, network.hidden_layer, network.head]


def parameters(network: QNetwork) -> list[nn.Parameter]:
    """w1, b1, w2, b2, w3, b3: the order of every Layers list."""
    return [t for layer in linear_layers(network) for t in (layer.weight, layer.bias)]


def views(network: QNetwork) -> list[np.ndarray]:
    """The parameters as numpy arrays sharing the tensors' memory."""
    return [p.detach().numpy() for p in parameters(network)]


def _t(a: np.ndarray) -> np.ndarray:
    return a.swapaxes(-1, -2)


def _bias(b: np.ndarray) -> np.ndarray:
    """A bias broadcast over the batch rows: (out,) for one network, (K, 1, out) for K."""
    return b if b.ndim == 1 else b[:, None, :]


def forward(layers: Layers, x: np.ndarray) -> np.ndarray:
    """Eval-mode Q-values (dropout is the identity): one network's (2-D weights) for x (B, D) or (D,), or K
    networks' (3-D weights) for x (K, B, D)."""
    w1, b1, w2, b2, w3, b3 = layers
    h = np.maximum(x @ _t(w1) + _bias(b1), 0.0)
    h = np.maximum(h @ _t(w2) + _bias(b2), 0.0)
    return h @ _t(w3) + _bias(b3)


@dataclass(frozen=True)
class UpdateRule:
    gamma: float
    huber: bool  # SmoothL1Loss(beta=1); else MSE, both means
    double_dqn: bool
    all_outputs: bool  # Keras's fit on predict(s) with the action's column replaced
    alpha: float  # RMSprop
    eps: float
    lr: float
    products: str = "numpy"  # learner.products: whose BLAS runs the matrix products (products())

    @classmethod
    def of(
        cls,
        optimizer: torch.optim.RMSprop,
        gamma: float,
        loss: str,
        double_dqn: bool,
        all_outputs: bool,
        products: str = "numpy",
    ):
        group = optimizer.param_groups[0]
        return cls(gamma, loss == "huber", double_dqn, all_outputs, group["alpha"], group["eps"], group["lr"], products)


Product = Callable[[np.ndarray, np.ndarray, np.ndarray], object]  # (a, b, out): out = a @ b over a leading K axis


def torch_matmul(a: np.ndarray, b: np.ndarray, out: np.ndarray) -> np.ndarray:
    """np.matmul(a, b, out=out) for 3-D arrays by torch's bmm on the same memory, transposed views as they are.
    torch's CPU BLAS (MKL in the x86-64 wheels) takes a population's stacked 64 × 364 × 64 products in 37–40 µs per
    member against OpenBLAS's 52–58 here (docs/benchmarks.md), each member's product alike whatever K is."""
    torch.bmm(torch.from_numpy(a), torch.from_numpy(b), out=torch.from_numpy(out))
    return out


def products(rule: UpdateRule) -> Product:
    return _products(rule.products)


@functools.cache  # asked on every update; a library that fails to load raises, and is asked again next time
def _products(name: str) -> Product:
    if name == "numpy":
        return np.matmul
    if name == "torch":
        return torch_matmul
    return openblas.product(name)  # OpenBLAS with named kernels, loaded on first use


class Layout:
    """Where each parameter (w1, b1, w2, b2, w3, b3) lies in a network's flat row."""

    def __init__(self, shapes: Sequence[tuple[int, ...]]):
        self.shapes = [tuple(s) for s in shapes]
        self.offsets = [0]
        for shape in self.shapes:
            self.offsets.append(self.offsets[-1] + int(np.prod(shape)))
        self.size = self.offsets[-1]

    def views(self, flat: np.ndarray) -> list[np.ndarray]:
        """(K, *shape) views of a (K, P) array, one per parameter."""
        o, k = self.offsets, flat.shape[0]
        return [flat[:, o[i] : o[i + 1]].reshape(k, *shape) for i, shape in enumerate(self.shapes)]


def optimizer_state(optimizer: torch.optim.Optimizer, params: list[nn.Parameter]) -> list[dict]:
    """Each parameter's RMSprop state, created as torch.optim creates it on the first step."""
    state = optimizer.state
    for p in params:
        if not state[p]:
            state[p]["step"] = torch.tensor(0.0)
            state[p]["square_avg"] = torch.zeros_like(p, memory_format=torch.preserve_format)
    return [state[p] for p in params]


class FlatNetworks:
    """K networks (online, target, RMSprop's square_avg and step) in flat arrays; each member's torch tensors are
    rebound to views of its row, so torch, checkpoints and the target sync read and write these arrays."""

    def __init__(self, members: Sequence[tuple[QNetwork, QNetwork, torch.optim.RMSprop]]):
        self.layout = Layout([tuple(p.shape) for p in parameters(members[0][0])])
        k, size = len(members), self.layout.size
        self.q = np.empty((k, size), dtype=np.float32)
        self.target = np.empty((k, size), dtype=np.float32)
        self.square = np.empty((k, size), dtype=np.float32)
        self.steps = np.empty((k, len(self.layout.shapes)), dtype=np.float32)
        q_views, target_views, square_views = (self.layout.views(a) for a in (self.q, self.target, self.square))
        for row, (q, target, optimizer) in enumerate(members):
            params, target_params = parameters(q), parameters(target)
            states = optimizer_state(optimizer, params)
            for i, (p, t, state) in enumerate(zip(params, target_params, states, strict=True)):
                q_views[i][row] = p.detach().numpy()
                target_views[i][row] = t.detach().numpy()
                square_views[i][row] = state["square_avg"].numpy()
                self.steps[row, i] = float(state["step"])
                p.data = torch.from_numpy(q_views[i][row])
                t.data = torch.from_numpy(target_views[i][row])
                state["square_avg"] = torch.from_numpy(square_views[i][row])
                state["step"] = torch.from_numpy(self.steps[row, i, ...])  # a 0-d view

    @property
    def size(self) -> int:
        return self.q.shape[0]


class Scratch:
    """The update's intermediate arrays, reused across updates of one shape."""

    def __init__(self) -> None:
        self.shape: tuple[int, ...] | None = None
        self._arrays: dict[str, np.ndarray] = {}
        self._views: dict[str, tuple[np.ndarray, Layout, list[np.ndarray]]] = {}

    def ready(self, shape: tuple[int, ...]) -> None:
        if self.shape != shape:
            self.shape = shape
            self.grad = np.empty(shape, dtype=np.float32)

    def views(self, name: str, layout: Layout, flat: np.ndarray) -> list[np.ndarray]:
        """layout.views(flat), made again only when another array comes (a population passes the same flat
        arrays on every update)."""
        held = self._views.get(name)
        if held is None or held[0] is not flat or held[1] is not layout:
            held = self._views[name] = (flat, layout, layout.views(flat))
        return held[2]

    def array(self, name: str, shape: tuple[int, ...]) -> np.ndarray:
        """The float32 array `name` of this shape, allocated when the shape changes."""
        a = self._arrays.get(name)
        if a is None or a.shape != shape:
            a = self._arrays[name] = np.empty(shape, dtype=np.float32)
        return a


def _forward_into(layers: Layers, x: np.ndarray, scratch: Scratch, name: str, matmul: Product) -> np.ndarray:
    """forward() of K networks on x (K, B, D), into the scratch arrays `name`*."""
    w1, b1, w2, b2, w3, b3 = layers
    k, rows = x.shape[0], x.shape[1]
    hidden = (k, rows, w1.shape[1])
    z1, h1 = scratch.array(name + "z1", hidden), scratch.array(name + "h1", hidden)
    matmul(x, _t(w1), z1)
    _bias_relu(z1, _dense(b1), h1, _NO_MASK, False)
    z2, h2 = scratch.array(name + "z2", (k, rows, w2.shape[1])), scratch.array(name + "h2", (k, rows, w2.shape[1]))
    matmul(h1, _t(w2), z2)
    _bias_relu(z2, _dense(b2), h2, _NO_MASK, False)
    values = scratch.array(name + "q", (k, rows, w3.shape[1]))
    matmul(h2, _t(w3), values)
    _add_bias(values, _dense(b3))
    return values


def td_update(
    rule: UpdateRule,
    layout: Layout,
    q: np.ndarray,
    target: np.ndarray,
    square: np.ndarray,
    batch: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    mask: np.ndarray | None,
    online: np.ndarray,
    scratch: Scratch | None = None,
) -> np.ndarray:
    """One TD step of K networks, in place on q and square (flat (K, P) rows, Layout); target is read only.
    batch: obs (K, B, D), action (K, B), reward, next_obs, done. mask: (K, B, H) dropout masks or None.
    online (K,): bootstrap from the online network (ROBOTIS's first target_update steps). Returns the K losses.

    The products are BLAS calls (rule.products: openblas.py's, numpy's or torch's); what lies between them (bias,
    ReLU, dropout, the TD target, the loss's gradient, the ReLUs' gradients, the bias gradients) is a few compiled
    passes that round every operation as numpy's separate operations round it (test_fused compares the two bit for
    bit, with either library's products)."""
    scratch = scratch or Scratch()
    scratch.ready(q.shape)
    if rule.products in openblas.CORES:
        return _td_update_compiled(rule, layout, q, target, square, batch, mask, online, scratch)
    obs, action, reward, next_obs, done = batch
    k, rows = obs.shape[0], obs.shape[1]
    q_layers, target_layers = scratch.views("q", layout, q), scratch.views("target", layout, target)
    w1, b1, w2, b2, w3, b3 = q_layers
    matmul = products(rule)
    next_values = _forward_into(target_layers, next_obs, scratch, "t", matmul)
    use_online = bool(online.any())
    online_values = (
        _forward_into(q_layers, next_obs, scratch, "n", matmul) if use_online or rule.double_dqn else next_values
    )
    wanted_q = scratch.array("wanted_q", (k, rows))
    _td_target(next_values, online_values, online, rule.double_dqn, reward, done, np.float32(rule.gamma), wanted_q)
    first, second = (k, rows, w1.shape[1]), (k, rows, w2.shape[1])
    z1, h1 = scratch.array("z1", first), scratch.array("h1", first)
    matmul(obs, _t(w1), z1)
    _bias_relu(z1, _dense(b1), h1, _NO_MASK, False)
    z2, h2 = scratch.array("z2", second), scratch.array("h2", second)
    matmul(h1, _t(w2), z2)
    _bias_relu(z2, _dense(b2), h2, _NO_MASK if mask is None else mask, mask is not None)
    q_values = scratch.array("q", (k, rows, w3.shape[1]))
    matmul(h2, _t(w3), q_values)
    # eval-mode values of obs (no dropout): the targets of the outputs other than the action's
    wanted = _forward_into(q_layers, obs, scratch, "o", matmul) if rule.all_outputs else q_values
    outputs = q_values.shape[2] if rule.all_outputs else 1
    errors = scratch.array("error", (k, rows, outputs))
    dq = scratch.array("dq", q_values.shape)
    n = rows * outputs
    scale = np.float32(2.0 / n)
    _td_error(
        q_values, _dense(b3), action, wanted_q, wanted, rule.all_outputs, rule.huber, np.float32(n), scale, errors, dq
    )
    error = errors if rule.all_outputs else errors[..., 0]
    if rule.huber:
        losses = _huber_losses(error)
    else:  # each member's squared error as one BLAS dot, as for a run alone
        losses = np.array([float(e @ e) / n for e in error.reshape(k, -1)])
    dz2 = scratch.array("dz2", second)
    matmul(dq, w3, dz2)
    dz1 = scratch.array("dz1", first)
    gw1, gb1, gw2, gb2, gw3, gb3 = scratch.views("grad", layout, scratch.grad)
    _relu_grad(dz2, z2, _NO_MASK if mask is None else mask, mask is not None)
    matmul(dz2, w2, dz1)
    # A contiguous dz1ᵀ: BLAS takes the 64 × 364 product of a transposed operand at two thirds of the speed
    dz1_t = scratch.array("dz1_t", (k, w1.shape[1], rows))
    sums = [scratch.array(f"gb{i}", g.shape) for i, g in enumerate((gb1, gb2, gb3))]
    _first_layer_grad(dz1, z1, dz1_t, *sums, dz2, dq)
    for grad, total in zip((gb1, gb2, gb3), sums, strict=True):
        grad[...] = total
    matmul(dz1_t, obs, gw1)
    matmul(_t(dz2), h1, gw2)
    matmul(_t(dq), h2, gw3)
    _rmsprop(rule, q, square, scratch.grad)
    return losses


def _huber_losses(error: np.ndarray) -> np.ndarray:
    """Each member's mean SmoothL1Loss(beta=1) over its errors (K, ...), as numpy's operations give it."""
    absolute = np.abs(error)
    return np.where(absolute < 1.0, 0.5 * error * error, absolute - 0.5).mean(axis=tuple(range(1, error.ndim)))


def _td_update_compiled(
    rule: UpdateRule,
    layout: Layout,
    q: np.ndarray,
    target: np.ndarray,
    square: np.ndarray,
    batch: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
    mask: np.ndarray | None,
    online: np.ndarray,
    scratch: Scratch,
) -> np.ndarray:
    """td_update on the workspace's OpenBLAS: the members one after the other in one compiled call, each member's
    whole step (its products, as the same sgemm calls, the passes between them, its RMSprop step) done before the
    next one's starts, in activation arrays of one member's size, which stay in the core's cache; nothing is left
    to Python but this call. Bit for bit td_update's other path (test_fused)."""
    openblas.load(rule.products)
    obs, action, reward, next_obs, done = batch
    k, rows = obs.shape[0], obs.shape[1]
    for name, a in (("parameters", q), ("square_avg", square), ("gradients", scratch.grad)):
        if not a.flags.c_contiguous:  # a row's views would not be the parameters
            raise ValueError(f"td_update: {name} must be one contiguous (K, P) array, got strides {a.strides}")
    for name, a in (("obs", obs), ("next_obs", next_obs)):
        if not a.flags.c_contiguous or a.dtype != np.float32:
            raise ValueError(
                f"td_update: {name} must be a contiguous float32 (K, B, D) array, got {a.dtype} strides {a.strides}"
            )
    (h1, _), (h2, _), (actions, _) = layout.shapes[0], layout.shapes[2], layout.shapes[4]
    outputs = actions if rule.all_outputs else 1
    work = tuple(
        scratch.array(f"m{i}", (1, rows, width))
        for i, width in enumerate((h1, h1, h2, h2, actions) * 3 + (actions, h2, h1))
    )
    transposed = scratch.array("m_dz1_t", (1, h1, rows))
    wanted_q = scratch.array("m_wanted_q", (1, rows))
    errors = scratch.array("error", (k, rows, outputs))
    masked = mask is not None
    masks = mask if mask is not None else scratch.array("m_no_mask", (k, 1, 1))
    losses = np.zeros(k)
    alpha = np.float32(rule.alpha)
    n = rows * outputs
    _member_steps(
        q,
        target,
        square,
        scratch.grad,
        obs,
        action,
        reward,
        next_obs,
        done,
        masks,
        masked,
        online,
        np.asarray(layout.offsets, dtype=np.int64),
        np.float32(rule.gamma),
        rule.double_dqn,
        rule.all_outputs,
        rule.huber,
        n,
        (alpha, np.float32(1.0) - alpha, np.float32(rule.eps), np.float32(rule.lr)),
        work,
        transposed,
        wanted_q,
        errors,
        losses,
    )
    if rule.huber:
        return _huber_losses(errors if rule.all_outputs else errors[..., 0])
    return losses


@njit(cache=True, error_model="numpy")
def _forward_member(flat, k, offsets, x, z1, h1, z2, h2, values, mask, masked, head_bias):  # pragma: no cover
    """The forward pass of row k of the flat networks on x (1, B, D), into z1 ... values (each (1, B, width)):
    the dropout mask on the second layer when masked (training), the head's bias added when head_bias (the TD
    error adds it itself)."""
    at = flat.ctypes.data + k * flat.strides[0]
    rows, d, first, second, actions = x.shape[1], x.shape[2], z1.shape[2], z2.shape[2], values.shape[2]
    o = offsets
    gemm, nt, t = openblas.gemm, openblas.NO_TRANS, openblas.TRANS
    gemm(nt, t, rows, first, d, x.ctypes.data, d, at + 4 * o[0], d, z1.ctypes.data, first)
    _bias_relu(z1, flat[k : k + 1, o[1] : o[2]], h1, mask, False)
    gemm(nt, t, rows, second, first, h1.ctypes.data, first, at + 4 * o[2], first, z2.ctypes.data, second)
    _bias_relu(z2, flat[k : k + 1, o[3] : o[4]], h2, mask, masked)
    gemm(nt, t, rows, actions, second, h2.ctypes.data, second, at + 4 * o[4], second, values.ctypes.data, actions)
    if head_bias:
        _add_bias(values, flat[k : k + 1, o[5] : o[6]])


@njit(cache=True, error_model="numpy")
def _member_steps(
    q,
    target,
    square,
    grad,
    obs,
    action,
    reward,
    next_obs,
    done,
    mask,
    masked,
    online,
    offsets,
    gamma,
    double_dqn,
    all_outputs,
    huber,
    n,
    rmsprop,
    work,
    transposed,
    wanted_q,
    errors,
    losses,
):  # pragma: no cover - compiled
    """Each member's TD step in turn: the products are the calls openblas.matmul makes for td_update's other path
    (the same flags and leading dimensions), the passes the same kernels on the member's slices."""
    tz1, th1, tz2, th2, tq, nz1, nh1, nz2, nh2, nq, z1, h1, z2, h2, qv, dq, dz2, dz1 = work
    rows, d = obs.shape[1], obs.shape[2]
    first, second, actions = z1.shape[2], z2.shape[2], qv.shape[2]
    o = offsets
    gemm, nt, t = openblas.gemm, openblas.NO_TRANS, openblas.TRANS
    alpha, one_minus_alpha, eps, lr = rmsprop
    for k in range(obs.shape[0]):
        x, x_next, member_mask = obs[k : k + 1], next_obs[k : k + 1], mask[k : k + 1]
        _forward_member(target, k, o, x_next, tz1, th1, tz2, th2, tq, member_mask, False, True)
        bootstrap = tq
        if online[k] or double_dqn:
            _forward_member(q, k, o, x_next, nz1, nh1, nz2, nh2, nq, member_mask, False, True)
            bootstrap = nq
        _td_target(tq, bootstrap, online[k : k + 1], double_dqn, reward[k : k + 1], done[k : k + 1], gamma, wanted_q)
        _forward_member(q, k, o, x, z1, h1, z2, h2, qv, member_mask, masked, False)
        wanted = qv
        if all_outputs:  # eval-mode values of obs, into the online forward's arrays (used above, free now)
            _forward_member(q, k, o, x, nz1, nh1, nz2, nh2, nq, member_mask, False, True)
            wanted = nq
        error = errors[k : k + 1]
        outputs = error.shape[2]
        _td_error(
            qv,
            q[k : k + 1, o[5] : o[6]],
            action[k : k + 1],
            wanted_q,
            wanted,
            all_outputs,
            huber,
            np.float32(n),
            np.float32(2.0 / n),
            error,
            dq,
        )
        if not huber:
            losses[k] = np.float64(openblas.self_dot(rows * outputs, error.ctypes.data)) / n
        at, g = q.ctypes.data + k * q.strides[0], grad.ctypes.data + k * grad.strides[0]
        gemm(nt, nt, rows, second, actions, dq.ctypes.data, actions, at + 4 * o[4], second, dz2.ctypes.data, second)
        _relu_grad(dz2, z2, member_mask, masked)
        gemm(nt, nt, rows, first, second, dz2.ctypes.data, second, at + 4 * o[2], first, dz1.ctypes.data, first)
        _first_layer_grad(
            dz1,
            z1,
            transposed,
            grad[k : k + 1, o[1] : o[2]],
            grad[k : k + 1, o[3] : o[4]],
            grad[k : k + 1, o[5] : o[6]],
            dz2,
            dq,
        )
        gemm(nt, nt, first, d, rows, transposed.ctypes.data, rows, x.ctypes.data, d, g + 4 * o[0], d)
        gemm(t, nt, second, first, rows, dz2.ctypes.data, second, h1.ctypes.data, first, g + 4 * o[2], first)
        gemm(t, nt, actions, second, rows, dq.ctypes.data, actions, h2.ctypes.data, second, g + 4 * o[4], second)
        _rmsprop_kernel(q[k], square[k], grad[k], alpha, one_minus_alpha, eps, lr)


def _dense(a: np.ndarray) -> np.ndarray:
    """A (K, n) view of the flat rows as one contiguous array: the kernels' loops vectorise only over those."""
    return np.ascontiguousarray(a)


# The kernels below reproduce numpy's results exactly: float32 throughout, every operation in numpy's order, no
# fastmath (nothing fused or reordered); np.maximum(x, 0.0) is x for x > 0 or NaN, else +0.0; a multiplication
# by a boolean mask is a multiplication by 1.0 or 0.0 (signed zeros as numpy's); a sum over the batch axis adds the
# rows in order, as numpy's reduction over a non-contiguous axis does.
_NO_MASK = np.ones((1, 1, 1), dtype=np.float32)


@njit(cache=True, error_model="numpy")
def _bias_relu(z, b, h, mask, masked):  # pragma: no cover - compiled
    """z += b (per member); h = max(z, 0), times the dropout mask when masked."""
    for k in range(z.shape[0]):
        for i in range(z.shape[1]):
            for j in range(z.shape[2]):
                v = z[k, i, j] + b[k, j]
                z[k, i, j] = v
                r = v if (v > 0.0 or v != v) else np.float32(0.0)
                h[k, i, j] = r * mask[k, i, j] if masked else r


@njit(cache=True, error_model="numpy")
def _add_bias(z, b):  # pragma: no cover - compiled
    for k in range(z.shape[0]):
        for i in range(z.shape[1]):
            for j in range(z.shape[2]):
                z[k, i, j] = z[k, i, j] + b[k, j]


@njit(cache=True, error_model="numpy")
def _td_target(target_values, online_values, online, double_dqn, reward, done, gamma, out):  # pragma: no cover
    """reward + γ·(1 − done)·Q'(s', a*): the bootstrap network's values (the online network's for `online`
    members), at their maximum, or at the online network's first argmax (double DQN)."""
    actions = target_values.shape[2]
    for k in range(target_values.shape[0]):
        values = online_values if online[k] else target_values
        for i in range(target_values.shape[1]):
            if double_dqn:
                best, top = 0, online_values[k, i, 0]
                for a in range(1, actions):  # numpy's argmax: the first maximum, or the first NaN
                    if top != top:
                        break
                    v = online_values[k, i, a]
                    if v > top or v != v:
                        best, top = a, v
                next_q = values[k, i, best]
            else:
                next_q = values[k, i, 0]
                for a in range(1, actions):  # numpy's max propagates NaN
                    v = values[k, i, a]
                    if v > next_q or v != v:
                        next_q = v
                    if next_q != next_q:
                        break
            out[k, i] = reward[k, i] + (gamma * (np.float32(1.0) - done[k, i])) * next_q


@njit(cache=True, error_model="numpy")
def _td_error(q_values, b, action, wanted_q, wanted, all_outputs, huber, n, scale, error, dq):  # pragma: no cover
    """q_values += b; the error of the action's value (error[..., 0]) or of every output (the others against
    `wanted`), and the loss's gradient dq: clip(error, ±1) / n (Huber) or error · scale (squared error, 2 / n)."""
    for k in range(q_values.shape[0]):
        for i in range(q_values.shape[1]):
            chosen = action[k, i]
            for a in range(q_values.shape[2]):
                v = q_values[k, i, a] + b[k, a]
                q_values[k, i, a] = v
                if all_outputs:
                    e = v - (wanted_q[k, i] if a == chosen else wanted[k, i, a])
                    error[k, i, a] = e
                elif a == chosen:
                    e = v - wanted_q[k, i]
                    error[k, i, 0] = e
                else:
                    dq[k, i, a] = np.float32(0.0)
                    continue
                if huber:
                    g = e
                    if e < -1.0:
                        g = np.float32(-1.0)
                    elif e > 1.0:
                        g = np.float32(1.0)
                    dq[k, i, a] = g / n
                else:
                    dq[k, i, a] = e * scale


@njit(cache=True, error_model="numpy")
def _relu_grad(dz, z, mask, masked):  # pragma: no cover - compiled
    """dz *= (z > 0), then *= the dropout mask when masked."""
    for k in range(dz.shape[0]):
        for i in range(dz.shape[1]):
            for j in range(dz.shape[2]):
                g = dz[k, i, j] * (np.float32(1.0) if z[k, i, j] > 0.0 else np.float32(0.0))
                dz[k, i, j] = g * mask[k, i, j] if masked else g


@njit(cache=True, error_model="numpy")
def _first_layer_grad(dz1, z1, dz1_t, gb1, gb2, gb3, dz2, dq):  # pragma: no cover - compiled
    """dz1 *= (z1 > 0) into its transpose dz1_t; the three bias gradients, each the sum of its rows in order."""
    for k in range(dz1.shape[0]):
        gb1[k, :] = np.float32(0.0)
        gb2[k, :] = np.float32(0.0)
        gb3[k, :] = np.float32(0.0)
        for i in range(dz1.shape[1]):
            for j in range(dz1.shape[2]):
                g = dz1[k, i, j] * (np.float32(1.0) if z1[k, i, j] > 0.0 else np.float32(0.0))
                dz1_t[k, j, i] = g
                gb1[k, j] += g
            for j in range(dz2.shape[2]):
                gb2[k, j] += dz2[k, i, j]
            for j in range(dq.shape[2]):
                gb3[k, j] += dq[k, i, j]


def _rmsprop(rule: UpdateRule, p: np.ndarray, square: np.ndarray, grad: np.ndarray) -> None:
    """torch.optim.RMSprop's step (no momentum, not centred), over every parameter of every network at once:
    square = α·square + ((1 − α)·g)·g, p −= (lr·g) / (√square + ε), each operation rounded to float32 in that
    order, as nine numpy passes over the arrays round it (test_fused), in one pass."""
    for name, a in (("parameters", p), ("square_avg", square), ("gradients", grad)):
        if not a.flags.c_contiguous:  # reshape would copy, and the step would be lost
            raise ValueError(f"rmsprop: {name} must be one contiguous (K, P) array, got strides {a.strides}")
    alpha = np.float32(rule.alpha)
    _rmsprop_kernel(
        p.reshape(-1),
        square.reshape(-1),
        grad.reshape(-1),
        alpha,
        np.float32(1.0) - alpha,  # 1 − α in float32, as torch.optim has it
        np.float32(rule.eps),
        np.float32(rule.lr),
    )


# error_model="numpy": no zero-division check in the loop, which would keep LLVM from vectorising it (√square + ε
# is never 0). Without fastmath nothing is fused or reordered, so every operation rounds as numpy's does.
@njit(cache=True, error_model="numpy")
def _rmsprop_kernel(p, square, grad, alpha, one_minus_alpha, eps, lr):  # pragma: no cover - compiled
    for i in range(p.size):
        g = grad[i]
        s = square[i] * alpha + (g * one_minus_alpha) * g
        square[i] = s
        p[i] -= (g * lr) / (np.sqrt(s) + eps)


class FusedUpdate:
    """One agent's update: td_update on its row (K = 1) of a FlatNetworks, its own or a population's."""

    def __init__(
        self,
        q: QNetwork,
        target: QNetwork,
        optimizer: torch.optim.RMSprop,
        rule: UpdateRule,
        dropout_generator: MaskGenerator,
    ):
        self.q, self.target, self.optimizer, self.rule = q, target, optimizer, rule
        self.keep = 1.0 - q.dropout.p
        self.dropout_generator = dropout_generator
        self._mask: np.ndarray | None = None
        self._scratch = Scratch()
        self.refresh()

    def refresh(self) -> None:
        """Flat arrays of its own, filled from the tensors: after loading a state (loading an optimizer state
        replaces its tensors; parameters are copied in place)."""
        self.attach(FlatNetworks([(self.q, self.target, self.optimizer)]), 0)

    def attach(self, networks: FlatNetworks, row: int) -> None:
        """Update through row `row` of `networks` (which holds this agent's tensors)."""
        self.networks, self.row = networks, row
        self.q_layers = views(self.q)
        one = slice(row, row + 1)
        # The same view objects on every update, so the scratch keeps their parameter views (Scratch.views)
        self._rows = (networks.q[one], networks.target[one], networks.square[one], networks.steps[one])

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        return forward(self.q_layers, obs)

    def greedy(self, obs: np.ndarray) -> int:
        return int(np.argmax(self.q_values(obs)))

    def mask(self, rows: int) -> np.ndarray | None:
        """The next training step's dropout mask (rows × hidden), None without dropout."""
        if self.keep >= 1.0:
            return None
        shape = (rows, self.q_layers[2].shape[0])
        if self._mask is None or self._mask.shape != shape:
            self._mask = np.empty(shape, dtype=np.float32)
        self.dropout_generator.fill(self._mask, self.keep)
        return self._mask

    def __call__(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        next_obs: np.ndarray,
        done: np.ndarray,
        bootstrap_online: bool = False,
    ) -> float:
        mask = self.mask(obs.shape[0])
        q, target, square, steps = self._rows
        losses = td_update(
            self.rule,
            self.networks.layout,
            q,
            target,
            square,
            (obs[None], action[None], reward[None], next_obs[None], done[None]),
            None if mask is None else mask[None],
            np.array([bootstrap_online]),
            self._scratch,
        )
        steps += 1
        return float(losses[0])
