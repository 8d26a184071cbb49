"""SE(2) pose algebra on (..., 3) arrays and GMapping's odometry motion model."""

from __future__ import annotations

import numpy as np


def wrap(a: np.ndarray | float) -> np.ndarray:
    return (np.asarray(a) + np.pi) % (2 * np.pi) - np.pi


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a (+) b: pose b, given in frame a, expressed in a's parent frame."""
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    return np.stack(
        [
            a[..., 0] + c * b[..., 0] - s * b[..., 1],
            a[..., 1] + s * b[..., 0] + c * b[..., 1],
            wrap(a[..., 2] + b[..., 2]),
        ],
        axis=-1,
    )


def inverse(a: np.ndarray) -> np.ndarray:
    a = np.asarray(a, dtype=np.float64)
    c, s = np.cos(a[..., 2]), np.sin(a[..., 2])
    return np.stack([-c * a[..., 0] - s * a[..., 1], s * a[..., 0] - c * a[..., 1], wrap(-a[..., 2])], axis=-1)


def relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a^-1 (+) b: where b is, seen from a."""
    return compose(inverse(a), b)


class MotionModel:
    """MotionModel::drawFromMotion: the odometry increment, in the previous odometry pose's frame, perturbed per
    particle by Gaussians whose standard deviations grow with the increment (srr, srt, str, stt as GMapping's code
    uses them: srt couples translation into rotation, str rotation into translation)."""

    def __init__(self, srr: float, srt: float, str_: float, stt: float):
        self.srr, self.srt, self.str, self.stt = srr, srt, str_, stt

    def sample(self, poses: np.ndarray, odom_new: np.ndarray, odom_old: np.ndarray, rng: np.random.Generator):
        d = relative(odom_old, odom_new)
        dx, dy, dth = abs(d[0]), abs(d[1]), abs(d[2])
        n = poses.shape[0]
        sxy = 0.3 * self.srr
        noisy = np.empty((n, 3))
        noisy[:, 0] = d[0] + rng.normal(0.0, 1.0, n) * (self.srr * dx + self.str * dth + sxy * dy)
        noisy[:, 1] = d[1] + rng.normal(0.0, 1.0, n) * (self.srr * dy + self.str * dth + sxy * dx)
        noisy[:, 2] = d[2] + rng.normal(0.0, 1.0, n) * (self.stt * dth + self.srt * np.hypot(d[0], d[1]))
        return compose(poses, noisy)
