"""tf on a simulated clock: waits count wall time (in lockstep sim time stands still while a node waits), and the
robot's pose in a corrected frame is the latest correction composed with the odometry (pose = map→odom ∘ odom)."""

from __future__ import annotations

import time

import rospy
import tf2_ros
from geometry_msgs.msg import Transform, TransformStamped
from nav_msgs.msg import Odometry

from tb_common.se2 import Pose, compose, yaw_from_quaternion

TF_ERRORS = (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException)


def lookup_wall(
    buffer: tf2_ros.Buffer, target: str, source: str, stamp: rospy.Time, timeout: float, poll: float = 0.002
) -> TransformStamped:
    """The transform target <- source at `stamp`, retried for `timeout` wall seconds; raises the last tf error.
    A stamp already out of the buffer ("into the past") fails at once: the past will not come back."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            return buffer.lookup_transform(target, source, stamp)
        except TF_ERRORS as exc:
            if time.monotonic() > deadline or "into the past" in str(exc) or rospy.is_shutdown():
                raise
        time.sleep(poll)


def transform_pose(t: Transform) -> Pose:
    """A planar transform as (x, y, yaw)."""
    return t.translation.x, t.translation.y, yaw_from_quaternion(t.rotation)


def odometry_pose(msg: Odometry) -> Pose:
    p = msg.pose.pose
    return p.position.x, p.position.y, yaw_from_quaternion(p.orientation)


def corrected_pose(correction: Transform, odom: Odometry) -> Pose:
    """The robot in the correction's frame: frame -> odom composed with the odometry pose."""
    return compose(transform_pose(correction), odometry_pose(odom))
