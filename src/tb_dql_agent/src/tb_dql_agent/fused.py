"""The DQN update of the default learner (Fig. 2 network, RMSprop) written out with hand-derived gradients.

At batch 64 with 64 hidden units every tensor op takes microseconds, so autograd's graph, nn.Module dispatch and
torch.optim's bookkeeping cost more than the arithmetic. This is the same computation done with a dozen fused
ops: forward, TD target, backward through the three layers and dropout, RMSprop. It reads and writes the very
parameters and the optimizer's state (`square_avg`, `step`) that the autograd path uses, so checkpoints, resume and
the target sync do not know which path ran. The dropout mask is drawn exactly as torch's CPU dropout draws it
(bernoulli_(1 - p) on a tensor of the activations' shape), so both paths consume the same random numbers.
"""

from __future__ import annotations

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
    return [network.body[0], network.body[2], network.head]


class FusedUpdate:
    def __init__(
        self,
        q: QNetwork,
        target: QNetwork,
        optimizer: torch.optim.RMSprop,
        gamma: float,
        loss: str,
        double_dqn: bool = False,
    ):
        self.q_layers, self.target_layers = _layers(q), _layers(target)
        self.params = [t for layer in self.q_layers for t in (layer.weight, layer.bias)]
        self.optimizer = optimizer
        self.gamma, self.huber, self.double_dqn = gamma, loss == "huber", double_dqn
        self.keep = 1.0 - q.body[4].p

    @staticmethod
    def forward(layers: list[nn.Linear], x: torch.Tensor) -> torch.Tensor:
        """Eval-mode Q-values (dropout is the identity)."""
        h = torch.relu(torch.addmm(layers[0].bias, x, layers[0].weight.t()))
        h = torch.relu(torch.addmm(layers[1].bias, h, layers[1].weight.t()))
        return torch.addmm(layers[2].bias, h, layers[2].weight.t())

    @torch.no_grad()
    def __call__(
        self, obs: torch.Tensor, action: torch.Tensor, reward: torch.Tensor, next_obs: torch.Tensor, done: torch.Tensor
    ) -> float:
        if self.double_dqn:  # the online network picks, the target network values (eval mode)
            best = self.forward(self.q_layers, next_obs).argmax(dim=1, keepdim=True)
            next_q = self.forward(self.target_layers, next_obs).gather(1, best).squeeze(1)
        else:
            next_q = self.forward(self.target_layers, next_obs).max(dim=1).values
        target = reward + self.gamma * (1.0 - done) * next_q
        l1, l2, l3 = self.q_layers
        z1 = torch.addmm(l1.bias, obs, l1.weight.t())
        h1 = torch.relu(z1)
        z2 = torch.addmm(l2.bias, h1, l2.weight.t())
        h2 = torch.relu(z2)
        if self.keep < 1.0:
            mask = torch.empty_like(h2).bernoulli_(self.keep).div_(self.keep)
            h2 = h2 * mask
        q = torch.addmm(l3.bias, h2, l3.weight.t())
        index = action.unsqueeze(1)
        error = q.gather(1, index).squeeze(1) - target
        n = error.shape[0]
        if self.huber:  # SmoothL1Loss(beta=1), mean
            absolute = error.abs()
            loss = torch.where(absolute < 1.0, 0.5 * error * error, absolute - 0.5).mean()
            g = error.clamp(-1.0, 1.0).div_(n)
        else:  # MSELoss, mean
            loss = error.pow(2).mean()
            g = error.mul(2.0 / n)
        dq = torch.zeros_like(q).scatter_(1, index, g.unsqueeze(1))
        grads = [dq.t().mm(h2), dq.sum(0)]
        dz2 = dq.mm(l3.weight).mul_(z2 > 0)
        if self.keep < 1.0:
            dz2.mul_(mask)
        grads[:0] = [dz2.t().mm(h1), dz2.sum(0)]
        dz1 = dz2.mm(l2.weight).mul_(z1 > 0)
        grads[:0] = [dz1.t().mm(obs), dz1.sum(0)]
        self._rmsprop(grads)
        return float(loss)

    def _rmsprop(self, grads: list[torch.Tensor]) -> None:
        """torch.optim.RMSprop's single-tensor step for alpha, eps, lr of the group, on its own state."""
        group = self.optimizer.param_groups[0]
        alpha, eps, lr = group["alpha"], group["eps"], group["lr"]
        state = self.optimizer.state
        squares = []
        for p in self.params:
            s = state[p]
            if not s:
                s["step"] = torch.tensor(0.0)
                s["square_avg"] = torch.zeros_like(p, memory_format=torch.preserve_format)
            s["step"] += 1
            squares.append(s["square_avg"])
        torch._foreach_mul_(squares, alpha)
        torch._foreach_addcmul_(squares, grads, grads, value=1.0 - alpha)
        avg = torch._foreach_sqrt(squares)
        torch._foreach_add_(avg, eps)
        torch._foreach_addcdiv_(self.params, grads, avg, value=-lr)
