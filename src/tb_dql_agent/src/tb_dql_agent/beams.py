"""Any LiDAR's beam layout onto the state's beams (the paper's 360, 1° apart from 0 rad, as the LDS-01 publishes
them). The LDS-02 (TurtleBot3s since 2022) publishes 230-260 beams, a different count from scan to scan; a 720-beam
LiDAR has more than the state. Each state beam takes the closest valid return among the beams within half a state
beam of its angle, so a close obstacle seen by one beam is never averaged or dropped away; a state beam with none
takes the nearest beam by angle, and one farther than a beam from any (a scan that does not cover the circle) has no
return. The LDS-01's own layout passes through unchanged."""

from __future__ import annotations

import math

import numpy as np


class LayoutError(ValueError):
    """A scan whose layout cannot be placed on the state's beams."""


def layout_problem(ranges: int, angle_min: float, angle_increment: float) -> str | None:
    """What keeps a scan's layout from being placed on the state's beams; None: nothing."""
    if ranges == 0:
        return "ranges: expected a non-empty list, got none"
    if not (math.isfinite(angle_min) and math.isfinite(angle_increment) and angle_increment != 0.0):
        return (
            f"angle_min {angle_min}, angle_increment {angle_increment}: expected finite numbers, the increment "
            "non-zero"
        )
    return None


class BeamResampler:
    def __init__(self, beams: int):
        self.beams = beams
        self._plans: dict[tuple[int, float, float], tuple[np.ndarray, np.ndarray] | None] = {}

    def __call__(
        self, ranges: np.ndarray, angle_min: float, angle_increment: float, source: str = "/scan"
    ) -> np.ndarray:
        r = np.asarray(ranges, dtype=np.float32)
        if r.ndim != 1:
            raise LayoutError(f"{source}: ranges: expected a list, got shape {r.shape}")
        problem = layout_problem(r.size, angle_min, angle_increment)
        if problem:
            raise LayoutError(f"{source}: {problem}")
        key = (r.size, float(angle_min), float(angle_increment))
        if key not in self._plans:
            if len(self._plans) > 512:  # an LDS-02 cycles through a few dozen layouts
                self._plans.clear()
            self._plans[key] = self._plan(*key)
        plan = self._plans[key]
        if plan is None:
            return r
        bins, fill = plan
        valid = np.isfinite(r) & (r > 0.0)  # 0 and inf are the drivers' no-returns
        out = np.full(self.beams, np.inf, dtype=np.float32)
        np.minimum.at(out, bins[valid], r[valid])
        empty = ~np.isfinite(out) & (fill >= 0)
        out[empty] = np.where(valid[fill[empty]], r[fill[empty]], np.float32(np.inf))
        return out

    def _plan(self, n: int, angle_min: float, increment: float) -> tuple[np.ndarray, np.ndarray] | None:
        """(the state beam of each source beam, the nearest source beam of each state beam or -1); None: identity."""
        step = 2.0 * math.pi / self.beams
        if n == self.beams and abs(increment - step) < 1e-6 and abs(math.remainder(angle_min, 2 * math.pi)) < 1e-6:
            # float32 message fields: within a micro-radian each beam is its own state beam
            return None
        angles = np.mod(angle_min + increment * np.arange(n), 2.0 * math.pi)
        bins = np.mod(np.rint(angles / step).astype(np.int64), self.beams)
        targets = step * np.arange(self.beams)
        gap = np.abs(np.angle(np.exp(1j * (targets[:, None] - angles[None, :]))))  # circular, (beams, n)
        nearest = gap.argmin(axis=1)
        reach = max(abs(increment), step)
        fill = np.where(gap[np.arange(self.beams), nearest] <= reach, nearest, -1)
        return bins, fill
