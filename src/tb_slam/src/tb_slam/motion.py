"""GMapping's odometry motion model (the SE(2) algebra is tb_common.se2)."""

from __future__ import annotations

import numpy as np

from tb_common.se2 import compose_array, relative_array


class MotionModel:
    """MotionModel::drawFromMotion: the odometry increment, in the previous odometry pose's frame, perturbed per
    particle by Gaussians whose standard deviations grow with the increment (srr, srt, str, stt as GMapping's code
    uses them: srt couples translation into rotation, str rotation into translation)."""

    def __init__(self, srr: float, srt: float, str_: float, stt: float):
        self.srr, self.srt, self.str, self.stt = srr, srt, str_, stt

    def sample(self, poses: np.ndarray, odom_new: np.ndarray, odom_old: np.ndarray, rng: np.random.Generator):
        d = relative_array(odom_old, odom_new)
        dx, dy, dth = abs(d[0]), abs(d[1]), abs(d[2])
        n = poses.shape[0]
        sxy = 0.3 * self.srr
        noisy = np.empty((n, 3))
        noisy[:, 0] = d[0] + rng.normal(0.0, 1.0, n) * (self.srr * dx + self.str * dth + sxy * dy)
        noisy[:, 1] = d[1] + rng.normal(0.0, 1.0, n) * (self.srr * dy + self.str * dth + sxy * dx)
        noisy[:, 2] = d[2] + rng.normal(0.0, 1.0, n) * (self.stt * dth + self.srt * np.hypot(d[0], d[1]))
        return compose_array(poses, noisy)
