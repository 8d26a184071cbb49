"""Differential-drive kinematics: exact arc integration and command limits."""

from __future__ import annotations

import math
from dataclasses import dataclass

from numba import njit


@njit(cache=True)
def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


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


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation about z, as the simulator publishes it."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def yaw_from_quaternion(q) -> float:
    """Yaw of anything with x, y, z, w attributes (geometry_msgs/Quaternion, or the tuple's names). The form that
    does not assume |q| = 1: a message's quaternion is often a little off unit length (float32 round trips,
    hand-written poses), and 1 - 2(y² + z²) would then turn it into a different yaw."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z)


def compose_pose(a: tuple[float, float, float], b: tuple[float, float, float]) -> tuple[float, float, float]:
    """a ∘ b for SE(2) poses (x, y, yaw): b given in a's frame, returned in a's parent frame."""
    ax, ay, ath = a
    bx, by, bth = b
    c, s = math.cos(ath), math.sin(ath)
    return ax + c * bx - s * by, ay + s * bx + c * by, wrap_angle(ath + bth)
