"""Particle weights as GMapping keeps them, the effective sample size, and low-variance resampling."""

from __future__ import annotations

import numpy as np


def normalized(log_weights: np.ndarray, ogain: float) -> np.ndarray:
    """GridSlamProcessor::normalize: w_i = exp((l_i - l_max) / (ogain N)), summing to 1. The gain flattens the
    beam log-likelihoods, which would otherwise make one particle take all the weight after every scan."""
    n = log_weights.shape[0]
    w = np.exp((log_weights - np.max(log_weights)) / (ogain * n))
    return w / w.sum()


def neff(weights: np.ndarray) -> float:
    return float(1.0 / np.sum(weights * weights))


def entropy(weights: np.ndarray) -> float:
    w = weights[weights > 0]
    return float(-np.sum(w * np.log(w)))


def systematic(weights: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """uniform_resampler::resampleIndexes: one uniform offset, then a stride of 1 / N through the cumulative weights."""
    n = weights.shape[0]
    positions = (rng.random() + np.arange(n)) / n
    cumulative = np.cumsum(weights)
    cumulative[-1] = 1.0
    return np.searchsorted(cumulative, positions, side="right").clip(0, n - 1)


def slot_assignment(indexes: np.ndarray) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """Lay the resampled particles out so that surviving particles keep their slot (and their map) and only the
    slots of dropped particles are overwritten: returns (parent of each slot, [(from slot, to slot) copies])."""
    n = indexes.shape[0]
    counts = np.bincount(indexes, minlength=n)
    parent = np.arange(n)
    free = [k for k in range(n) if counts[k] == 0]
    copies: list[tuple[int, int]] = []
    for k in range(n):
        for _ in range(counts[k] - 1):
            slot = free.pop()
            parent[slot] = k
            copies.append((k, slot))
    return parent, copies
