"""Preallocated ring-buffer replay memory that stores each observation once.

A transition lives at the slot of its observation s; s' is the observation in `next_slot`. Consecutive steps of an
episode share slots (s' of step t is s of step t+1), so a run of T steps in E episodes uses T + E observation slots.
The arrays are anonymous memory maps, whose pages the OS maps lazily (a short run only touches what it fills), in
huge pages where the kernel offers them: sampling reads rows scattered over hundreds of megabytes, and with 4 KiB pages
nearly every row is a TLB miss (docs/benchmarks.md, "Replay memory in huge pages").
"""

from __future__ import annotations

import mmap

import numpy as np
import numpy.typing as npt
from numba import njit

Batch = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]  # obs, action, reward, next_obs, done


def lazy_zeros(shape: tuple[int, ...], dtype: npt.DTypeLike) -> np.ndarray:
    """A zeroed array in an anonymous map of its own, advised into transparent huge pages (Linux's
    MADV_HUGEPAGE; a kernel without them, or with them off, keeps its small pages: only the speed differs)."""
    dtype = np.dtype(dtype)
    nbytes = max(int(np.prod(shape)) * dtype.itemsize, 1)
    region = mmap.mmap(-1, nbytes, flags=mmap.MAP_PRIVATE | mmap.MAP_ANONYMOUS)
    advice = getattr(mmap, "MADV_HUGEPAGE", None)
    if advice is not None:
        try:
            region.madvise(advice)
        except OSError:  # EINVAL: a kernel built without transparent huge pages
            pass
    return np.frombuffer(region, dtype=dtype, count=int(np.prod(shape))).reshape(shape)


class ReplayBuffer:
    def __init__(self, capacity: int, obs_dim: int, dtype: str = "float32", seed: int = 0):
        if capacity < 2:
            raise ValueError(f"replay capacity: expected >= 2, got {capacity}")
        if dtype not in ("float32", "float16"):
            raise ValueError(f"replay dtype: expected 'float32' or 'float16', got {dtype!r}")
        self.capacity, self.obs_dim = capacity, obs_dim
        self.obs = lazy_zeros((capacity, obs_dim), dtype)
        self.action = lazy_zeros((capacity,), np.int64)
        self.reward = lazy_zeros((capacity,), np.float32)
        self.done = lazy_zeros((capacity,), np.float32)
        self.next_slot = lazy_zeros((capacity,), np.int64)
        self.valid = lazy_zeros((capacity,), bool)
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
