"""LaserScans in any layout (0..2pi LDS-01, zero-centred, any beam count) turned into what the filter consumes."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


class LaserScanError(ValueError):
    """A scan the filter cannot use; the message names the field, expected and received values."""


@dataclass(frozen=True)
class Beams:
    """Beam directions in the laser frame and sanitised ranges: 0.0 marks a beam without a usable return."""

    ranges: np.ndarray
    cos: np.ndarray
    sin: np.ndarray

    @property
    def count(self) -> int:
        return int(self.ranges.shape[0])

    @property
    def valid(self) -> int:
        return int(np.count_nonzero(self.ranges))


def beam_angles(count: int, angle_min: float, angle_increment: float) -> np.ndarray:
    """angle_min + i * increment: never an assumed span (the LDS-01 and Gazebo disagree on the last beam)."""
    return angle_min + np.arange(count) * angle_increment


def prepare(
    ranges: np.ndarray | list[float],
    angle_min: float,
    angle_increment: float,
    range_min: float,
    max_range: float,
    where: str = "scan",
) -> Beams:
    """Beams from a LaserScan's fields. No-return beams in either convention (0.0 as the LDS-01 driver sends, inf
    as REP 117), NaN, and ranges outside [range_min, max_range] are skipped, as GMapping skips them."""
    r = np.asarray(ranges, dtype=np.float64)
    if r.ndim != 1 or r.size == 0:
        raise LaserScanError(f"{where}: ranges: expected a non-empty list of ranges, got shape {r.shape}")
    for name, value in (("angle_min", angle_min), ("angle_increment", angle_increment), ("range_min", range_min)):
        if not math.isfinite(value):
            raise LaserScanError(f"{where}: {name}: expected a finite number, got {value}")
    if angle_increment == 0.0:
        raise LaserScanError(f"{where}: angle_increment: expected a non-zero beam spacing, got 0.0")
    if not max_range > 0:
        raise LaserScanError(f"{where}: range_max: expected > 0, got {max_range}")
    with np.errstate(invalid="ignore"):
        usable = np.isfinite(r) & (r >= max(range_min, 1e-9)) & (r <= max_range)
    with np.errstate(over="ignore", invalid="ignore"):
        angles = beam_angles(r.size, angle_min, angle_increment)
    if not np.all(np.isfinite(angles)):
        raise LaserScanError(
            f"{where}: angle_min + i * angle_increment: not finite for {r.size} beams ({angle_increment})"
        )
    return Beams(np.where(usable, r, 0.0), np.cos(angles), np.sin(angles))
