"""Differential-drive kinematics: exact arc integration and command limits."""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit

from tb_common import burger, se2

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
    wheel_limited: bool = False  # a wheel was clamped to its limit: the robot drives (linear, angular) instead


def check_command(
    v: float,
    w: float,
    max_linear: float,
    max_angular: float,
    max_wheel: float = 0.0,
    wheel_separation: float = burger.WHEEL_SEPARATION,
) -> CommandCheck:
    """Refuse non-finite commands (robot stops), clamp out-of-limit ones; `problem` says which and why. Then, with
    `max_wheel` > 0, clamp each wheel's speed on its own, as the OpenCR firmware does: a turn too hard for the outer
    wheel runs slower and wider, and that is not a mistake of the command's (no problem)."""
    if not (math.isfinite(v) and math.isfinite(w)):
        return CommandCheck(0.0, 0.0, f"non-finite command (linear.x={v}, angular.z={w}) refused; stopping")
    cv = min(max_linear, max(-max_linear, v))
    cw = min(max_angular, max(-max_angular, w))
    problem = ""
    if cv != v or cw != w:
        problem = (
            f"command (linear.x={v:.3f}, angular.z={w:.3f}) clamped to limits "
            f"(|v| <= {max_linear}, |w| <= {max_angular}): ({cv:.3f}, {cw:.3f})"
        )
    if max_wheel > 0.0:
        half = 0.5 * wheel_separation
        left, right = cv - cw * half, cv + cw * half
        cl, cr = min(max_wheel, max(-max_wheel, left)), min(max_wheel, max(-max_wheel, right))
        if cl != left or cr != right:
            return CommandCheck(0.5 * (cl + cr), (cr - cl) / wheel_separation, problem, True)
    return CommandCheck(cv, cw, problem)
