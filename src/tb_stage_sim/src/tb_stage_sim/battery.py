"""A scripted battery for the robot stand-in: volts over sim time, linear between the points, the last one held
after them (a swap is a step up)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from itertools import pairwise


def is_profile(points: Sequence) -> bool:
    """[[t, volts], ...] with times increasing from >= 0 and finite, positive volts; empty: no battery."""
    try:
        pairs = [(float(t), float(v)) for t, v in points]
    except (TypeError, ValueError):
        return False
    times = [t for t, _ in pairs]
    return all(math.isfinite(t) and t >= 0 and math.isfinite(v) and v > 0 for t, v in pairs) and times == sorted(
        set(times)
    )


def voltage_at(points: Sequence, t: float) -> float:
    """The profile's voltage at sim time t (s)."""
    if t <= points[0][0]:
        return float(points[0][1])
    for (t0, v0), (t1, v1) in pairwise(points):
        if t <= t1:
            return float(v0 + (v1 - v0) * (t - t0) / (t1 - t0))
    return float(points[-1][1])
