"""SE(2) poses (x, y, yaw) in REP 103 units: composition, inverse, angle wrapping and yaw <-> quaternion.

Two forms of one algebra: scalar functions on (x, y, yaw) tuples (math, for per-step code that must give the same
bits in-process and in the nodes) and `*_array` functions on (..., 3) numpy arrays (per-particle code)."""

from __future__ import annotations

import math

import numpy as np

Pose = tuple[float, float, float]


def wrap_angle(a: float) -> float:
    """Angle in [-pi, pi)."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def compose(a: Pose, b: Pose) -> Pose:
    """a ∘ b: pose b, given in frame a, expressed in a's parent frame."""
    ax, ay, ath = a
    bx, by, bth = b
    c, s = math.cos(ath), math.sin(ath)
    return ax + c * bx - s * by, ay + s * bx + c * by, wrap_angle(ath + bth)


def inverse(a: Pose) -> Pose:
    ax, ay, ath = a
    c, s = math.cos(ath), math.sin(ath)
    return -c * ax - s * ay, s * ax - c * ay, wrap_angle(-ath)


def relative(a: Pose, b: Pose) -> Pose:
    """a⁻¹ ∘ b: where b is, seen from a."""
    return compose(inverse(a), b)


def wrap_array(a: np.ndarray | float) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def compose_array(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """compose() over (..., 3) arrays (broadcasting)."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    return np.stack(
        [
            a[..., 0] + c * b[..., 0] - s * b[..., 1],
            a[..., 1] + s * b[..., 0] + c * b[..., 1],
            wrap_array(a[..., 2] + b[..., 2]),
        ],
        axis=-1,
    )


def inverse_array(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    return np.stack([-c * a[..., 0] - s * a[..., 1], s * a[..., 0] - c * a[..., 1], wrap_array(-a[..., 2])], axis=-1)


def relative_array(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return compose_array(inverse_array(a), b)


def quaternion_from_yaw(yaw: float) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation about z."""
    return 0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0)


def yaw_from_quaternion(q) -> float:
    """Yaw of anything with x, y, z, w attributes (geometry_msgs/Quaternion). The form that does not assume
    |q| = 1: a message's quaternion is often a little off unit length (float32 round trips, hand-written poses),
    and 1 - 2(y² + z²) would then turn it into a different yaw."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), q.w * q.w + q.x * q.x - q.y * q.y - q.z * q.z)
