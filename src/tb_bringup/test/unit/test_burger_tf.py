"""The Burger's fixed transforms as robot.launch publishes them."""

import pytest
import rospy

from tb_bringup.ros.burger_tf import BurgerTfConfig, messages
from tb_common.config import ConfigError, from_dict


def test_the_urdf_offsets_under_the_bringups_frame_names():
    a, b = messages(BurgerTfConfig(base_frame="tb3/base_footprint"), rospy.Time(3))
    assert (a.header.frame_id, a.child_frame_id, b.header.frame_id, b.child_frame_id) == (
        "tb3/base_footprint", "base_link", "base_link", "base_scan",
    )  # fmt: skip
    assert (a.transform.translation.z, a.transform.rotation.w) == (0.010, 1.0)
    t = b.transform.translation
    assert (t.x, t.y, t.z) == (-0.032, 0.0, 0.172)  # turtlebot3_burger.urdf.xacro's scan_joint
    assert a.header.stamp == rospy.Time(3)


def test_an_unknown_parameter_is_named():
    with pytest.raises(ConfigError, match="scan_frme"):
        from_dict(BurgerTfConfig, {"scan_frme": "laser"}, source="/burger_tf", prefix="~")
