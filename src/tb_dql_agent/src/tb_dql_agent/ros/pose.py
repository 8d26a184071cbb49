"""Where the robot is at a scan: its odometry, or its odometry corrected by tf (pose_frame -> odom, e.g. SLAM's
map -> odom). The tf buffer is handed in (a listener fills it in the node, a test fills a stub)."""

from __future__ import annotations

from typing import Protocol

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry

from tb_common.ros.tf import TF_ERRORS, corrected_pose, lookup_wall, odometry_pose
from tb_dql_agent.env import EpisodeInterruptedError, Pose


class TransformSource(Protocol):
    def lookup_transform(self, target: str, source: str, stamp: rospy.Time) -> TransformStamped: ...


class OdometryPose:
    def __call__(self, odom: Odometry) -> Pose:
        return odometry_pose(odom)


class CorrectedPose:
    """The odometry pose of the scan's instant composed with the latest pose_frame -> odom. SLAM's correction
    changes only at its updates (GMapping holds it between them), so waiting for one dated after the scan would add
    latency and change nothing."""

    def __init__(self, buffer: TransformSource, frame: str, timeout: float = 2.0):
        self.buffer, self.frame, self.timeout = buffer, frame, timeout

    def __call__(self, odom: Odometry) -> Pose:
        frame = odom.header.frame_id or "odom"
        # Wall time, and only until the first correction arrives: in lockstep nothing moves while we wait.
        try:
            t = lookup_wall(self.buffer, self.frame, frame, rospy.Time(0), timeout=self.timeout, poll=0.05)
        except TF_ERRORS as exc:
            raise EpisodeInterruptedError(f"tf {self.frame} -> {frame} (is SLAM running?): {exc}") from None
        return corrected_pose(t.transform, odom)
