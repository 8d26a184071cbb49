"""Scan sanitising and the 364-value state of paper §3.1."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


class ObservationError(ValueError):
    """A scan that cannot be turned into a state (wrong beam count)."""


def sanitize_ranges(ranges: np.ndarray, range_max: float, beams: int, source: str = "/scan") -> np.ndarray:
    """No return (0.0, inf, NaN) and anything beyond range_max become range_max, as the LDS-01 sees nothing there."""
    r = np.asarray(ranges, dtype=np.float32)
    if r.shape != (beams,):
        raise ObservationError(f"{source}: expected {beams} ranges, got {r.shape[0] if r.ndim == 1 else r.shape}")
    out = np.empty(beams, dtype=np.float32)
    _sanitize(r, np.float32(range_max), out)
    return out


def heading_to(x: float, y: float, yaw: float, tx: float, ty: float) -> float:
    """Paper §3.1: 0 when facing the point, ±π facing away; angle to turn counter-clockwise (REP 103) to face it."""
    a = math.atan2(ty - y, tx - x) - yaw
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def build_state(
    ranges: np.ndarray,
    beam_angles: np.ndarray,
    pose: tuple[float, float, float],
    goal: tuple[float, float],
    range_max: float,
    out: np.ndarray,
    scaled: bool = True,
) -> np.ndarray:
    """Fill `out` (364 float32) with: ranges / range_max, heading to goal / π, distance to goal / range_max,
    closest obstacle distance / range_max, heading to closest obstacle / π. Scaling keeps every input in about
    [-1, 1]; the same function builds the state for every way of training and on the robot. Unscaled (ROBOTIS's
    learner): metres and radians."""
    n = ranges.shape[0]
    x, y, yaw = pose
    # float32 scaling as numpy's out[:n] *= 1 / range_max rounds it (the Python float taken as float32)
    k = _copy_scaled(ranges, np.float32(1.0 / range_max if scaled else 1.0), out)
    obstacle_heading = (float(beam_angles[k]) + math.pi) % (2.0 * math.pi) - math.pi
    if not scaled:
        out[n] = heading_to(x, y, yaw, *goal)
        out[n + 1] = math.hypot(goal[0] - x, goal[1] - y)
        out[n + 2] = float(ranges[k])
        out[n + 3] = obstacle_heading
        return out
    out[n] = heading_to(x, y, yaw, *goal) / math.pi
    out[n + 1] = math.hypot(goal[0] - x, goal[1] - y) / range_max
    out[n + 2] = float(ranges[k]) / range_max
    out[n + 3] = obstacle_heading / math.pi
    return out


# Compiled passes for the per-step work (each is a dozen numpy calls' overhead otherwise); test_observation holds
# the numpy operations they equal bit for bit.
@njit(cache=True)
def _sanitize(r, range_max, out):  # pragma: no cover - compiled
    for i in range(r.shape[0]):
        v = r[i]
        out[i] = range_max if (not math.isfinite(v) or v <= 0.0 or v > range_max) else v


@njit(cache=True)
def _copy_scaled(ranges, scale, out):  # pragma: no cover - compiled
    """out[:n] = ranges · scale (float32); the index of the first minimum (or the first NaN), as np.argmin's."""
    k = 0
    for i in range(ranges.shape[0]):
        v = ranges[i]
        out[i] = np.float32(v) * scale
        best = ranges[k]
        if best == best and (v < best or v != v):
            k = i
    return k
