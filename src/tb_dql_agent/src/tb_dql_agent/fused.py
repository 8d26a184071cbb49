"""The DQN update of the default learner (Fig. 2 network, RMSprop) written out with hand-derived gradients.

At batch 64 with 64 hidden units every tensor op takes microseconds, so autograd's graph, nn.Module dispatch,
torch.optim's bookkeeping and even torch's per-op dispatch cost more than the arithmetic. This is the same
computation in plain numpy on views of the torch tensors: forward, TD target, backward through the three layers
and dropout, RMSprop. It reads and writes the very parameters and the optimizer's state (`square_avg`, `step`) that
the autograd path uses, so checkpoints, resume and the target sync do not know which path ran. The dropout mask is
drawn by torch exactly as its CPU dropout draws it (bernoulli_(1 - p) on a tensor of the activations' shape), so
both paths consume the same random numbers.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from tb_dql_agent.network import QNetwork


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


def _layers(network: QNetwork) -> list[nn.Linear]:
    return [network.input_layer, network.hidden_layer, network.head]


def _views(layers: list[nn.Linear]) -> list[tuple[np.ndarray, np.ndarray]]:
    """(weight, bias) of each layer as numpy arrays sharing the tensors' memory."""
    return [(layer.weight.detach().numpy(), layer.bias.detach().numpy()) for layer in layers]


def forward(layers: list[tuple[np.ndarray, np.ndarray]], x: np.ndarray) -> np.ndarray:
    """Eval-mode Q-values (dropout is the identity) for a batch or a single observation."""
    (w1, b1), (w2, b2), (w3, b3) = layers
    h = np.maximum(x @ w1.T + b1, 0.0)
    h = np.maximum(h @ w2.T + b2, 0.0)
    return h @ w3.T + b3


class FusedUpdate:
    def __init__(
        self,
        q: QNetwork,
        target: QNetwork,
        optimizer: torch.optim.RMSprop,
        gamma: float,
        loss: str,
        double_dqn: bool = False,
        all_outputs: bool = False,
    ):
        self.q, self.target = q, target
        self.all_outputs = all_outputs  # Keras's fit on predict(s) with the action's column replaced
        self.params = [t for layer in _layers(q) for t in (layer.weight, layer.bias)]
        self.optimizer = optimizer
        self.gamma, self.huber, self.double_dqn = gamma, loss == "huber", double_dqn
        self.keep = 1.0 - q.dropout.p
        self._mask: torch.Tensor | None = None
        self.refresh()

    def refresh(self) -> None:
        """Take fresh views: loading an optimizer state replaces its tensors (parameters are copied in place)."""
        self.q_layers, self.target_layers = _views(_layers(self.q)), _views(_layers(self.target))
        state = self.optimizer.state
        for p in self.params:
            if not state[p]:  # torch.optim creates it lazily, on the first step
                state[p]["step"] = torch.tensor(0.0)
                state[p]["square_avg"] = torch.zeros_like(p, memory_format=torch.preserve_format)
        self.squares = [state[p]["square_avg"].numpy() for p in self.params]
        self.steps = [state[p]["step"] for p in self.params]

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        return forward(self.q_layers, obs)

    def greedy(self, obs: np.ndarray) -> int:
        return int(np.argmax(self.q_values(obs)))

    def _dropout_mask(self, shape: tuple[int, int]) -> np.ndarray:
        if self._mask is None or tuple(self._mask.shape) != shape:
            self._mask = torch.empty(shape)
        return self._mask.bernoulli_(self.keep).numpy() / np.float32(self.keep)

    def __call__(
        self,
        obs: np.ndarray,
        action: np.ndarray,
        reward: np.ndarray,
        next_obs: np.ndarray,
        done: np.ndarray,
        bootstrap_online: bool = False,
    ) -> float:
        bootstrap = self.q_layers if bootstrap_online else self.target_layers
        if self.double_dqn:  # the online network picks, the target network values (eval mode)
            best = forward(self.q_layers, next_obs).argmax(axis=1)
            next_q = np.take_along_axis(forward(bootstrap, next_obs), best[:, None], 1)[:, 0]
        else:
            next_q = forward(bootstrap, next_obs).max(axis=1)
        target = reward + np.float32(self.gamma) * (np.float32(1.0) - done) * next_q
        (w1, b1), (w2, b2), (w3, b3) = self.q_layers
        z1 = obs @ w1.T
        z1 += b1
        h1 = np.maximum(z1, 0.0)
        z2 = h1 @ w2.T
        z2 += b2
        h2 = np.maximum(z2, 0.0)
        if self.keep < 1.0:
            mask = self._dropout_mask(h2.shape)
            h2 *= mask
        q = h2 @ w3.T
        q += b3
        rows = np.arange(q.shape[0])
        if self.all_outputs:
            wanted = forward(self.q_layers, obs)
            wanted[rows, action] = target
            error = q - wanted
        else:
            error = q[rows, action] - target
        n = error.size
        if self.huber:  # SmoothL1Loss(beta=1), mean
            absolute = np.abs(error)
            loss = float(np.where(absolute < 1.0, 0.5 * error * error, absolute - 0.5).mean())
            g = np.clip(error, -1.0, 1.0) / np.float32(n)
        else:  # MSELoss, mean
            loss = float(error.ravel() @ error.ravel()) / n
            g = error * np.float32(2.0 / n)
        if self.all_outputs:
            dq = g
        else:
            dq = np.zeros_like(q)
            dq[rows, action] = g
        dz2 = dq @ w3
        dz2 *= z2 > 0
        if self.keep < 1.0:
            dz2 *= mask
        dz1 = dz2 @ w2
        dz1 *= z1 > 0
        grads = [dz1.T @ obs, dz1.sum(0), dz2.T @ h1, dz2.sum(0), dq.T @ h2, dq.sum(0)]
        self._rmsprop(grads)
        return loss

    def _rmsprop(self, grads: list[np.ndarray]) -> None:
        """torch.optim.RMSprop's step for alpha, eps, lr of the group, on its own state."""
        group = self.optimizer.param_groups[0]
        alpha, eps, lr = np.float32(group["alpha"]), np.float32(group["eps"]), np.float32(group["lr"])
        params = [a for layer in self.q_layers for a in layer]
        for p, square, grad, step in zip(params, self.squares, grads, self.steps, strict=True):
            square *= alpha
            square += (np.float32(1.0) - alpha) * grad * grad
            p -= lr * grad / (np.sqrt(square) + eps)
            step += 1
