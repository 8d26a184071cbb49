"""Preallocated ring-buffer replay memory that stores each observation once.

A transition lives at the slot of its observation s; s' is the observation in `next_slot`. Consecutive steps of an
episode share slots (s' of step t is s of step t+1), so a run of T steps in E episodes uses T + E observation slots.
The arrays are allocated with np.zeros, whose pages the OS maps lazily: a short run only touches what it fills.
"""

from __future__ import annotations

import numpy as np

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
        picked = np.empty(0, dtype=np.int64)
        while picked.size < batch:
            cand = self.rng.integers(0, self.filled, size=2 * batch)
            picked = np.concatenate([picked, cand[self.valid[cand]]])
        idx = picked[:batch]
        if out is None:
            return (
                self.obs[idx].astype(np.float32, copy=False),
                self.action[idx],
                self.reward[idx],
                self.obs[self.next_slot[idx]].astype(np.float32, copy=False),
                self.done[idx],
            )
        obs, action, reward, next_obs, done = out
        # mode="clip": every index is in range by construction, and take's default mode ("raise") writes into a
        # temporary first and then copies it to `out`
        following = self.next_slot.take(idx, mode="clip")
        if self.obs.dtype == obs.dtype:
            self.obs.take(idx, axis=0, out=obs, mode="clip")
            self.obs.take(following, axis=0, out=next_obs, mode="clip")
        else:  # float16 storage: cast while copying
            obs[...] = self.obs[idx]
            next_obs[...] = self.obs[following]
        self.action.take(idx, out=action, mode="clip")
        self.reward.take(idx, out=reward, mode="clip")
        self.done.take(idx, out=done, mode="clip")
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
