"""The DQN update of the default learner (Fig. 2 network, RMSprop) written out with hand-derived gradients, for
one network or for K networks at once (population training).

At batch 64 with 64 hidden units every tensor op takes microseconds, so autograd's graph, nn.Module dispatch,
torch.optim's bookkeeping and even torch's per-op dispatch cost more than the arithmetic. This is the same
computation in plain numpy on views of the torch tensors: forward, TD target, backward through the three layers
and dropout; RMSprop is one compiled pass (numba) that rounds as numpy's operations would. It reads and writes
the very parameters and the optimizer's state (`square_avg`, `step`) that the autograd path uses, so checkpoints,
resume and the target sync do not know which path ran.

The K networks of `td_update` live in flat (K, P) arrays (`FlatNetworks`), every torch parameter and RMSprop
state tensor a view of its row, so that RMSprop is one pass over all parameters of all networks instead of
five operations per tensor. One agent is K = 1; a population member's step is the single run's step, since numpy's
stacked matmul runs the same BLAS product for each member.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch
from numba import njit
from torch import nn

from tb_dql_agent.network import QNetwork

Layers = Sequence[np.ndarray]  # w1, b1, w2, b2, w3, b3 (torch's Linear layout: weight (out, in))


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


def dropout_masks(generators: Sequence[torch.Generator], out: np.ndarray, keep: float) -> np.ndarray:
    """Fill out[k] from generators[k] with an inverted-dropout mask, 1 / keep with probability keep and 0 otherwise,
    drawn as torch's CPU dropout draws it (bernoulli_(keep) on the activations' shape): a run keeps the random
    stream, and the numbers, it had when torch's global generator drew its masks."""
    masks = torch.from_numpy(out)
    for generator, member in zip(generators, masks, strict=True):
        member.bernoulli_(keep, generator=generator)
    out /= np.float32(keep)
    return out


def _t(a: np.ndarray) -> np.ndarray:
    return np.swapaxes(a, -1, -2)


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

    @classmethod
    def of(cls, optimizer: torch.optim.RMSprop, gamma: float, loss: str, double_dqn: bool, all_outputs: bool):
        group = optimizer.param_groups[0]
        return cls(gamma, loss == "huber", double_dqn, all_outputs, group["alpha"], group["eps"], group["lr"])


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
    """The gradients' flat rows, reused across updates of one shape."""

    def __init__(self) -> None:
        self.shape: tuple[int, ...] | None = None

    def ready(self, shape: tuple[int, ...]) -> None:
        if self.shape != shape:
            self.shape = shape
            self.grad = np.empty(shape, dtype=np.float32)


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
    online (K,): bootstrap from the online network (ROBOTIS's first target_update steps). Returns the K losses."""
    scratch = scratch or Scratch()
    scratch.ready(q.shape)
    obs, action, reward, next_obs, done = batch
    q_layers, target_layers = layout.views(q), layout.views(target)
    next_values = forward(target_layers, next_obs)
    if online.any():
        next_values = np.where(online[:, None, None], forward(q_layers, next_obs), next_values)
    if rule.double_dqn:  # the online network picks, the bootstrap network values (eval mode)
        best = forward(q_layers, next_obs).argmax(axis=-1)
        next_q = np.take_along_axis(next_values, best[..., None], -1)[..., 0]
    else:
        next_q = next_values.max(axis=-1)
    wanted_q = reward + np.float32(rule.gamma) * (np.float32(1.0) - done) * next_q
    w1, b1, w2, b2, w3, b3 = q_layers
    z1 = obs @ _t(w1)
    z1 += _bias(b1)
    h1 = np.maximum(z1, 0.0)
    z2 = h1 @ _t(w2)
    z2 += _bias(b2)
    h2 = np.maximum(z2, 0.0)
    if mask is not None:
        h2 *= mask
    q_values = h2 @ _t(w3)
    q_values += _bias(b3)
    chosen = action[..., None]
    if rule.all_outputs:
        wanted = forward(q_layers, obs)
        np.put_along_axis(wanted, chosen, wanted_q[..., None], -1)
        error = q_values - wanted
    else:
        error = np.take_along_axis(q_values, chosen, -1)[..., 0] - wanted_q
    n = error[0].size
    member_axes = tuple(range(1, error.ndim))
    if rule.huber:
        absolute = np.abs(error)
        losses = np.where(absolute < 1.0, 0.5 * error * error, absolute - 0.5).mean(axis=member_axes)
        g = np.clip(error, -1.0, 1.0) / np.float32(n)
    else:  # each member's squared error as one BLAS dot, as for a run alone
        flat = error.reshape(error.shape[0], -1)
        losses = np.array([float(e @ e) / n for e in flat])
        g = error * np.float32(2.0 / n)
    if rule.all_outputs:
        dq = g
    else:
        dq = np.zeros_like(q_values)
        np.put_along_axis(dq, chosen, g[..., None], -1)
    dz2 = dq @ w3
    dz2 *= z2 > 0
    if mask is not None:
        dz2 *= mask
    dz1 = dz2 @ w2
    dz1 *= z1 > 0
    gw1, gb1, gw2, gb2, gw3, gb3 = layout.views(scratch.grad)
    # A contiguous dz1ᵀ: BLAS takes the 64 × 364 product of a transposed operand at two thirds of the speed
    np.matmul(np.ascontiguousarray(_t(dz1)), obs, out=gw1)
    dz1.sum(1, out=gb1)
    np.matmul(_t(dz2), h1, out=gw2)
    dz2.sum(1, out=gb2)
    np.matmul(_t(dq), h2, out=gw3)
    dq.sum(1, out=gb3)
    _rmsprop(rule, q, square, scratch.grad)
    return losses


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
        dropout_generator: torch.Generator,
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
        return dropout_masks([self.dropout_generator], self._mask[None], self.keep)[0]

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
        one = slice(self.row, self.row + 1)
        nets = self.networks
        losses = td_update(
            self.rule,
            nets.layout,
            nets.q[one],
            nets.target[one],
            nets.square[one],
            (obs[None], action[None], reward[None], next_obs[None], done[None]),
            None if mask is None else mask[None],
            np.array([bootstrap_online]),
            self._scratch,
        )
        nets.steps[one] += 1
        return float(losses[0])
