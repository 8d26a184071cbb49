"""The robot's pose at a scan: odometry alone, or odometry corrected by tf, on a stub buffer."""

import math

import pytest
from ros_fakes import StubTfBuffer, odom, transform

from tb_dql_agent.env import EpisodeInterruptedError
from tb_dql_agent.ros.pose import CorrectedPose, OdometryPose


def test_odometry_pose():
    x, y, yaw = OdometryPose()(odom(1.0, x=1.0, y=-0.5, yaw=0.3))
    assert (x, y) == (1.0, -0.5) and yaw == pytest.approx(0.3)


def test_the_pose_in_the_map_is_map_to_odom_composed_with_the_odometry():
    buffer = StubTfBuffer({("map", "odom"): transform("map", "odom", 1.0, 2.0, math.pi / 2)})
    x, y, yaw = CorrectedPose(buffer, "map")(odom(1.0, x=1.0, yaw=0.1))
    assert (x, y, yaw) == pytest.approx((1.0, 3.0, math.pi / 2 + 0.1))


def test_the_odometrys_own_frame_is_looked_up():
    buffer = StubTfBuffer({("map", "wheel_odom"): transform("map", "wheel_odom", 0.5, 0.0, 0.0)})
    assert CorrectedPose(buffer, "map")(odom(1.0, x=1.0, frame="wheel_odom"))[0] == pytest.approx(1.5)


def test_no_correction_interrupts_the_episode_after_the_wall_timeout():
    buffer = StubTfBuffer()
    with pytest.raises(EpisodeInterruptedError, match=r"tf map -> odom \(is SLAM running\?\)"):
        CorrectedPose(buffer, "map", timeout=0.1)(odom(1.0))
    assert buffer.lookups >= 2  # retried, not given up at once
