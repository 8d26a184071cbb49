"""Dropout masks from a random stream of each agent's own: torch's CPU generator, stepped in compiled code.

A mask is torch's bernoulli_(keep) on the activations' shape, which on the CPU draws two 32-bit numbers of the
generator's mt19937 per element and keeps it where their 53-bit uniform falls below keep (ATen's
bernoulli_distribution<double>). torch runs that loop at about 9 ns an element (≈ 38 µs a 64 × 64 mask, 6–7 % of
a population member's step); `MaskGenerator` keeps the same mt19937 state and runs the same draws as compiled
passes in 32-bit lanes (regenerating the state, tempering the words, comparing the pairs: each loop one that LLVM
vectorises), so a run's masks, and its numbers, are the ones torch's generator gives (test_dropout compares them with
torch's bit for bit). Its state reads and writes as torch.Generator's (`get_state`, `set_state`: the ByteTensor
of ATen's CPUGeneratorImplState), which is what checkpoints hold.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np
import torch
from numba import njit

# ATen's CPUGeneratorImplState: the legacy POD (int64 initial seed, int32 left, int32 seeded, uint64 next,
# uint64 state[624], the double normal cache) and the float normal cache, 5056 bytes in all.
_STATE_BYTES = 5056
_LEFT, _NEXT, _STATE = 8, 16, 24  # byte offsets; `seeded` follows `left`
_N, _M = 624, 397
_UPPER, _LOWER, _MATRIX = np.uint32(0x80000000), np.uint32(0x7FFFFFFF), np.uint32(0x9908B0DF)
_ONE, _ZERO = np.uint32(1), np.uint32(0)


class MaskGenerator:
    """A torch.Generator's dropout stream: get_state/set_state as torch's, masks drawn as bernoulli_ draws them."""

    def __init__(self, state: torch.Tensor | None = None):
        self._raw = bytearray(torch.Generator().get_state().numpy().tobytes())
        # The 32-bit words as uint32, with every constant of the kernels a uint32 too: no operation widens to 64
        # bits, so a vector register holds 16 words
        self._mt = np.empty(_N, dtype=np.uint32)
        self._cursor = np.empty(2, dtype=np.int64)  # the engine's left and next
        self._words = np.empty(0, dtype=np.uint32)  # a mask's draws, reused
        self.set_state(torch.get_rng_state() if state is None else state)

    def set_state(self, state: torch.Tensor) -> None:
        raw = state.numpy().tobytes()
        if len(raw) != _STATE_BYTES:
            raise ValueError(
                f"dropout generator state: expected {_STATE_BYTES} bytes (torch's CPU generator), got {len(raw)}"
            )
        left, seeded = np.frombuffer(raw, np.int32, 2, _LEFT)
        nxt = int(np.frombuffer(raw, np.uint64, 1, _NEXT)[0])
        if not seeded or not 0 < left <= _N or nxt + left - 1 > _N:
            raise ValueError(f"dropout generator state: not a seeded mt19937 (left {left}, next {nxt})")
        self._raw[:] = raw
        self._mt[:] = np.frombuffer(raw, np.uint64, _N, _STATE).astype(np.uint32)  # each word < 2^32
        self._cursor[:] = (left, nxt)

    def get_state(self) -> torch.Tensor:
        raw = self._raw
        raw[_LEFT : _LEFT + 4] = np.int32(self._cursor[0]).tobytes()
        raw[_NEXT : _NEXT + 8] = np.uint64(self._cursor[1]).tobytes()
        raw[_STATE : _STATE + 8 * _N] = self._mt.astype(np.uint64).tobytes()
        return torch.frombuffer(bytearray(raw), dtype=torch.uint8)

    def fill(self, out: np.ndarray, keep: float) -> None:
        """out (float32, contiguous) ← the inverted-dropout mask: 1 / keep with probability keep, else 0."""
        if out.dtype != np.float32 or not out.flags.c_contiguous:
            raise ValueError(f"dropout mask: expected a contiguous float32 array, got {out.dtype} {out.strides}")
        if self._words.shape[0] != 2 * out.size:
            self._words = np.empty(2 * out.size, dtype=np.uint32)
        _bernoulli(self._mt, self._cursor, self._words, out.reshape(-1), *_threshold(keep))


@functools.lru_cache(maxsize=8)
def _threshold(keep: float) -> tuple[np.uint32, np.uint32, np.float32]:
    """⌈keep · 2^53⌉ as its high and low 32 bits (exact: a power of two times a double, then its ceiling), and the
    kept units' scale 1 / keep in float32."""
    threshold = math.ceil(keep * 2.0**53)
    return np.uint32(threshold >> 32), np.uint32(threshold & 0xFFFFFFFF), np.float32(1.0) / np.float32(keep)


def dropout_masks(generators: Sequence[MaskGenerator], out: np.ndarray, keep: float) -> np.ndarray:
    """Fill out[k] from generators[k] with an inverted-dropout mask (the K members of a population)."""
    if len(generators) != out.shape[0]:
        raise ValueError(f"dropout masks: {len(generators)} generators for {out.shape[0]} members")
    for generator, member in zip(generators, out, strict=True):
        generator.fill(member, keep)
    return out


@njit(cache=True, inline="always")
def _twist(word, successor, far):  # pragma: no cover - compiled
    """The new value of a word from itself, its successor and the word 397 on: mt19937's recurrence."""
    y = (word & _UPPER) | (successor & _LOWER)
    return far ^ (y >> _ONE) ^ ((_ZERO - (successor & _ONE)) & _MATRIX)


@njit(cache=True)
def _regenerate(mt):  # pragma: no cover - compiled
    """The next 624 words of the stream, in place (ATen's MT19937RNGEngine::next_state). The indices wrap by
    splitting the loop, not by a modulo per word; in the second part a word reads one 227 back, already new, far
    enough for the vector lanes."""
    for i in range(_N - _M):
        mt[i] = _twist(mt[i], mt[i + 1], mt[i + _M])
    for i in range(_N - _M, _N - 1):
        mt[i] = _twist(mt[i], mt[i + 1], mt[i + _M - _N])
    mt[_N - 1] = _twist(mt[_N - 1], mt[0], mt[_M - 1])


@njit(cache=True, inline="always")
def _temper(y):  # pragma: no cover - compiled
    y ^= y >> np.uint32(11)
    y ^= (y << np.uint32(7)) & np.uint32(0x9D2C5680)
    y ^= (y << np.uint32(15)) & np.uint32(0xEFC60000)
    return y ^ (y >> np.uint32(18))


@njit(cache=True)
def _draw(mt, cursor, words):  # pragma: no cover - compiled
    """words ← the stream's next len(words) tempered 32-bit numbers. ATen's engine steps `left` down and `next`
    up by one a word and regenerates the state on the word that takes left to 0; with state (left, next) the
    words up to that one are mt[next : next + left - 1], so they are taken a block at a time."""
    left, nxt = cursor[0], cursor[1]
    pos = 0
    while pos < words.shape[0]:
        if left == 1:  # the next word regenerates: it is mt[0] of the new state, and left becomes _N
            _regenerate(mt)
            left, nxt = _N + 1, 0
        take = min(left - 1, words.shape[0] - pos)
        # Slices, indexed from 0: an index that might be negative is wrapped word by word, which keeps the loop
        # scalar (6x slower)
        source, target = mt[nxt : nxt + take], words[pos : pos + take]
        for j in range(take):
            target[j] = _temper(source[j])
        pos, left, nxt = pos + take, left - take, nxt + take
    cursor[0], cursor[1] = left, nxt


@njit(cache=True)
def _bernoulli(mt, cursor, words, out, high, low, scale):  # pragma: no cover - compiled
    """out[i] = scale where the i-th uniform lies below p, else 0. A uniform is two words, the first's low 21 bits
    above the second's 32, over 2^53 (ATen's random64 and uniform_real): below p exactly when those 53 bits are
    below threshold = ⌈p · 2^53⌉ = high · 2^32 + low, compared as two 32-bit halves."""
    _draw(mt, cursor, words)
    for i in range(out.shape[0]):
        first = words[2 * i] & np.uint32(0x1FFFFF)
        second = words[2 * i + 1]
        below = (first < high) | ((first == high) & (second < low))
        out[i] = scale if below else np.float32(0.0)
