"""The Q-network of paper Fig. 2: 364 → 64 → ReLU → 64 → ReLU → Dropout(0.2) → 5 (linear); optional dueling head."""

from __future__ import annotations

import math

import torch
from torch import nn


class QNetwork(nn.Module):
    def __init__(self, obs_dim: int, n_actions: int, hidden: int = 64, dropout: float = 0.2, dueling: bool = False):
        super().__init__()
        self.body = nn.Sequential(
            nn.Linear(obs_dim, hidden), nn.ReLU(), nn.Linear(hidden, hidden), nn.ReLU(), nn.Dropout(dropout)
        )
        self.dueling = dueling
        if dueling:
            self.value = nn.Linear(hidden, 1)
            self.advantage = nn.Linear(hidden, n_actions)
        else:
            self.head = nn.Linear(hidden, n_actions)

    # By name for the code that reads the layers (fused.py); `body` stays a Sequential so that checkpoints keep
    # their state_dict keys (body.0.weight, body.2.weight).
    @property
    def input_layer(self) -> nn.Linear:
        return self.body[0]

    @property
    def hidden_layer(self) -> nn.Linear:
        return self.body[2]

    @property
    def dropout(self) -> nn.Dropout:
        return self.body[4]

    def forward(self, obs: torch.Tensor, dropout_mask: torch.Tensor | None = None) -> torch.Tensor:
        """dropout_mask: the training step's mask (0 or 1 / keep per unit, dropout.py), applied in place of
        the Dropout layer, so that the mask comes from the agent's own generator in both update paths."""
        h = self.body(obs) if dropout_mask is None else self.body[:4](obs) * dropout_mask
        if not self.dueling:
            return self.head(h)
        a = self.advantage(h)
        return self.value(h) + a - a.mean(dim=-1, keepdim=True)


@torch.no_grad()
def lecun_uniform_(network: nn.Module) -> None:
    """Keras's `lecun_uniform` weights, U(±√(3 / fan_in)), and zero biases (turtlebot3_dqn's Dense layers)."""
    for layer in network.modules():
        if isinstance(layer, nn.Linear):
            limit = math.sqrt(3.0 / layer.in_features)
            layer.weight.uniform_(-limit, limit)
            layer.bias.zero_()
