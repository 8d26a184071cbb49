"""Preallocated ring-buffer replay memory that stores each observation once.

A transition lives at the slot of its observation s; s' is the observation in `next_slot`. Consecutive steps of an
episode share slots (s' of step t is s of step t+1), so a run of T steps in E episodes uses T + E observation slots.
The arrays are allocated with np.zeros, whose pages the OS maps lazily: a short run only touches what it fills.
"""

from __future__ import annotations

import numpy as np
from numba import njit

Batch = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # obs, action, reward, next_obs, done


class ReplayBuffer:
    def __init__(self, capacity: int, obs_dim: int, dtype: str = "float32", seed: int = 0):
        if capacity < 2:
            raise ValueError(f"replay capacity: expected >= 2, got {capacity}")
        if dtype not in ("float32", "float16"):
            raise ValueError(f"replay dtype: expected 'float32' or 'float16', got {dtype!r}")
        self.capacity, self.obs_dim = capacity, obs_dim
        self.obs = np.zeros((capacity, obs_dim), dtype=dtype)
        self.action = np.zeros(capacity, dtype=np.int64)
        self.reward = np.zeros(capacity, dtype=np.float32)
        self.done = np.zeros(capacity, dtype=np.float32)
        self.next_slot = np.zeros(capacity, dtype=np.int64)
        self.valid = np.zeros(capacity, dtype=bool)
        self.rng = np.random.default_rng(seed)
        self.write = 0  # next slot to fill
        self.filled = 0  # slots ever written, capped at capacity
        self.count = 0  # valid transitions
        self._last_next = -1  # slot of the last stored s', reused when the next transition starts from it

    def __len__(self) -> int:
        return self.count

    @property
    def nbytes(self) -> int:
        return sum(a.nbytes for a in (self.obs, self.action, self.reward, self.done, self.next_slot, self.valid))

    def _claim(self, obs: np.ndarray) -> int:
        slot = self.write
        if self.valid[slot]:
            self.valid[slot] = False
            self.count -= 1
        if slot == self._last_next:
            self._last_next = -1
        self.obs[slot] = obs
        self.write = (slot + 1) % self.capacity
        self.filled = min(self.filled + 1, self.capacity)
        return slot

    def add(
        self, obs: np.ndarray, action: int, reward: float, next_obs: np.ndarray, done: bool, continues: bool
    ) -> None:
        """`continues`: obs is the next_obs of the previous add (same episode), so its slot is reused."""
        slot = self._last_next if continues and self._last_next >= 0 else self._claim(obs)
        nxt = self._claim(next_obs)
        self.action[slot], self.reward[slot], self.done[slot] = action, reward, float(done)
        self.next_slot[slot] = nxt
        self.valid[slot] = True
        self.count += 1
        self._last_next = nxt

    def sample(self, batch: int, out: Batch | None = None) -> Batch:
        """`batch` transitions drawn uniformly, as (obs, action, reward, next_obs, done); into `out`'s arrays when
        given (a population's stacked batch), else new ones."""
        if self.count < batch:
            raise ValueError(f"replay: asked for {batch} transitions, only {self.count} stored")
        idx, have = np.empty(batch, dtype=np.int64), 0
        while have < batch:  # uniform over the stored transitions: candidates on invalid slots are drawn again
            have = _keep_valid(self.rng.integers(0, self.filled, size=2 * batch), self.valid, idx, have)
        if out is None:
            d = self.obs_dim
            out = (
                np.empty((batch, d), np.float32),
                np.empty(batch, np.int64),
                np.empty(batch, np.float32),
                np.empty((batch, d), np.float32),
                np.empty(batch, np.float32),
            )
        obs, action, reward, next_obs, done = out
        if self.obs.dtype == obs.dtype:
            _gather(self.obs, self.action, self.reward, self.done, self.next_slot, idx, *out)
        else:  # float16 storage: cast while copying
            following = self.next_slot[idx]
            obs[...], next_obs[...] = self.obs[idx], self.obs[following]
            action[...], reward[...], done[...] = self.action[idx], self.reward[idx], self.done[idx]
        return out

    def state_dict(self) -> dict:
        n = self.filled
        return {
            "obs": self.obs[:n].copy(),
            "action": self.action[:n].copy(),
            "reward": self.reward[:n].copy(),
            "done": self.done[:n].copy(),
            "next_slot": self.next_slot[:n].copy(),
            "valid": self.valid[:n].copy(),
            "meta": [self.write, self.filled, self.count, self._last_next, self.capacity, self.obs_dim],
        }

    def load_state_dict(self, state: dict) -> None:
        write, filled, count, last_next, capacity, obs_dim = (int(v) for v in state["meta"])
        if (capacity, obs_dim) != (self.capacity, self.obs_dim):
            raise ValueError(
                f"replay: checkpoint holds capacity {capacity} x {obs_dim}, "
                f"config asks {self.capacity} x {self.obs_dim}"
            )
        for key in ("obs", "action", "reward", "done", "next_slot", "valid"):
            getattr(self, key)[:filled] = np.asarray(state[key])
        self.write, self.filled, self.count, self._last_next = write, filled, count, last_next


# Compiled: a batch is a few kilobytes from scattered slots, and numpy's fancy indexing costs more per call than the
# copying.
@njit(cache=True)
def _keep_valid(candidates, valid, idx, have):  # pragma: no cover - compiled
    """Append the candidates on valid slots to idx[have:] in order, until it is full; the new count."""
    for c in candidates:
        if have == idx.shape[0]:
            break
        if valid[c]:
            idx[have] = c
            have += 1
    return have


@njit(cache=True)
def _gather(
    store, action, reward, done, next_slot, idx, obs_out, action_out, reward_out, next_out, done_out
):  # pragma: no cover
    for i in range(idx.shape[0]):
        slot = idx[i]
        following = next_slot[slot]
        for j in range(store.shape[1]):  # element loops: a row slice's assignment copies at half the speed
            obs_out[i, j] = store[slot, j]
        for j in range(store.shape[1]):
            next_out[i, j] = store[following, j]
        action_out[i] = action[slot]
        reward_out[i] = reward[slot]
        done_out[i] = done[slot]
