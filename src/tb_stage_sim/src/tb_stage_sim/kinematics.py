"""Differential-drive kinematics: exact arc integration and command limits."""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from tb_common import se2

# tb_common's wrap, compiled for the kernels below that call it
wrap_angle = njit(cache=True)(se2.wrap_angle)


@njit(cache=True)
def integrate_arc(x: float, y: float, th: float, v: float, w: float, dt: float) -> tuple[float, float, float]:
    """Pose after driving (v, w) for dt: the exact circular arc.

    Written as chord length times the mid-arc direction, which stays exact as w -> 0 (no v/w blow-up).
    """
    half = 0.5 * w * dt
    sinc = 1.0 - half * half / 6.0 if abs(half) < 1e-4 else math.sin(half) / half
    chord = v * dt * sinc
    mid = th + half
    return x + chord * math.cos(mid), y + chord * math.sin(mid), wrap_angle(th + w * dt)


@dataclass(frozen=True)
class CommandCheck:
    linear: float
    angular: float
    problem: str  # empty when the command was used as given


def check_command(v: float, w: float, max_linear: float, max_angular: float) -> CommandCheck:
    """Refuse non-finite commands (robot stops), clamp out-of-limit ones; `problem` says which and why."""
    if not (math.isfinite(v) and math.isfinite(w)):
        return CommandCheck(0.0, 0.0, f"non-finite command (linear.x={v}, angular.z={w}) refused; stopping")
    cv = min(max_linear, max(-max_linear, v))
    cw = min(max_angular, max(-max_angular, w))
    if cv != v or cw != w:
        return CommandCheck(
            cv,
            cw,
            f"command (linear.x={v:.3f}, angular.z={w:.3f}) clamped to limits "
            f"(|v| <= {max_linear}, |w| <= {max_angular}): ({cv:.3f}, {cw:.3f})",
        )
    return CommandCheck(v, w, "")
