"""The DQN learner: online and target Q-networks, ε-greedy action choice, one TD update per call."""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from tb_dql_agent import fused
from tb_dql_agent.config import LearnerConfig
from tb_dql_agent.dropout import MaskGenerator
from tb_dql_agent.network import QNetwork, lecun_uniform_


class DQNAgent:
    def __init__(self, config: LearnerConfig, obs_dim: int, n_actions: int, seed: int = 0):
        self.config, self.n_actions = config, n_actions
        torch.manual_seed(seed)
        self.q = QNetwork(obs_dim, n_actions, config.hidden, config.dropout, config.dueling)
        if config.robotis:
            lecun_uniform_(self.q)
        self.target = QNetwork(obs_dim, n_actions, config.hidden, config.dropout, config.dueling)
        self.target.load_state_dict(self.q.state_dict())
        self.target.eval()
        if config.optimizer == "rmsprop":  # ROBOTIS's Keras RMSprop(rho=0.9, epsilon=1e-6)
            self.optimizer = torch.optim.RMSprop(self.q.parameters(), lr=config.learning_rate, alpha=0.9, eps=1e-6)
        else:
            self.optimizer = torch.optim.Adam(self.q.parameters(), lr=config.learning_rate)
        self.loss_fn = nn.MSELoss() if config.loss == "mse" else nn.SmoothL1Loss()
        self.updates = 0
        self.last_max_q = math.nan
        self._obs = torch.zeros(1, obs_dim)
        # Dropout masks from a generator of the agent's own (both update paths), not torch's global one, so that many
        # agents in one process (a population) keep independent streams. It starts where the global generator stands
        # after the initialisation above, which drew every mask before: a run's numbers are the ones it had then.
        self.dropout_generator = MaskGenerator(torch.get_rng_state())
        # The same update with hand-written gradients where the configuration allows (fused.py); else autograd.
        self.fused = (
            fused.FusedUpdate(
                self.q,
                self.target,
                self.optimizer,
                fused.UpdateRule.of(
                    self.optimizer,
                    config.gamma,
                    config.loss,
                    config.double_dqn,
                    config.robotis,
                    config.products,
                ),
                self.dropout_generator,
            )
            if config.fused and fused.supports(self.q, self.optimizer)
            else None
        )

    def q_values(self, obs: np.ndarray) -> np.ndarray:
        if self.fused is not None:  # BLAS products on numpy arrays: no graph to keep out of (the decorator costs 1 %)
            return self.fused.q_values(obs)
        with torch.no_grad():
            self._obs[0] = torch.from_numpy(obs)
            self.q.eval()  # acting never uses dropout
            return self.q(self._obs)[0].numpy()

    def greedy(self, obs: np.ndarray) -> int:
        return int(np.argmax(self.q_values(obs)))  # the first of equal maxima, as torch's argmax

    def act(self, obs: np.ndarray, epsilon: float, rng: np.random.Generator) -> int:
        """ε-greedy; `last_max_q` is the largest Q-value of a greedy choice, NaN after a random one (which computes
        none: ROBOTIS's agent reports 0 there)."""
        self.last_max_q = math.nan
        if rng.random() < epsilon:
            return int(rng.integers(self.n_actions))
        q = self.q_values(obs)
        best = int(np.argmax(q))
        self.last_max_q = float(q[best])  # q.max(): argmax's first maximum, or its first NaN, as max propagates it
        return best

    @property
    def bootstraps_online(self) -> bool:
        """ROBOTIS bootstraps from the online network until target_update steps have run."""
        return self.config.robotis and self.updates < self.config.target_update

    def update(
        self, obs: np.ndarray, action: np.ndarray, reward: np.ndarray, next_obs: np.ndarray, done: np.ndarray
    ) -> float:
        online = self.bootstraps_online
        if self.fused is not None:
            loss = self.fused(obs, action, reward, next_obs, done, online)
            self.count_update()
            return loss
        obs_t, next_t = torch.from_numpy(obs), torch.from_numpy(next_obs)
        act_t = torch.from_numpy(action)
        rew_t, done_t = torch.from_numpy(reward), torch.from_numpy(done)
        self.q.eval()  # dropout only through the explicit mask below
        with torch.no_grad():  # targets in eval mode, as the actions were chosen
            bootstrap = self.q if online else self.target
            if self.config.double_dqn:
                best = self.q(next_t).argmax(dim=1, keepdim=True)
                next_q = bootstrap(next_t).gather(1, best).squeeze(1)
            else:
                next_q = bootstrap(next_t).max(dim=1).values
            target = rew_t + self.config.gamma * (1.0 - done_t) * next_q
            if self.config.robotis:  # Keras fits predict(s) with the action's column replaced: all outputs count
                wanted = self.q(obs_t).clone()
                wanted[torch.arange(len(act_t)), act_t] = target
        mask = self._dropout_mask(len(act_t))
        if self.config.robotis:
            loss_t = self.loss_fn(self.q(obs_t, mask), wanted)
        else:
            q = self.q(obs_t, mask).gather(1, act_t.unsqueeze(1)).squeeze(1)
            loss_t = self.loss_fn(q, target)
        self.optimizer.zero_grad(set_to_none=True)
        loss_t.backward()
        self.optimizer.step()
        self.count_update()
        return float(loss_t.detach())

    def _dropout_mask(self, rows: int) -> torch.Tensor | None:
        keep = 1.0 - self.config.dropout
        if keep >= 1.0:
            return None
        out = np.empty((rows, self.config.hidden), dtype=np.float32)
        self.dropout_generator.fill(out, keep)
        return torch.from_numpy(out)

    def count_update(self) -> None:
        """After each update (a population counts its members' batched updates here): the periodic target sync."""
        self.updates += 1
        if not self.config.robotis and self.updates % self.config.target_update == 0:
            self.target.load_state_dict(self.q.state_dict())

    def end_episode(self) -> None:
        """ROBOTIS syncs the target network at every episode end (Table 1's 2000 steps is only a log line there)."""
        if self.config.robotis:
            self.target.load_state_dict(self.q.state_dict())

    def state_dict(self) -> dict:
        return {
            "q": self.q.state_dict(),
            "target": self.target.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "updates": self.updates,
        }

    def load_state_dict(self, state: dict) -> None:
        self.q.load_state_dict(state["q"])
        self.target.load_state_dict(state["target"])
        self.optimizer.load_state_dict(state["optimizer"])
        self.updates = int(state["updates"])
        if self.fused is not None:
            self.fused.refresh()  # the optimizer's state tensors were replaced
