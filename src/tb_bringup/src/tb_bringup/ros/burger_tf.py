"""The Burger's fixed transforms, base_footprint -> base_link -> base_scan, on /tf_static: ROBOTIS's
turtlebot3_robot.launch does not start robot_state_publisher (turtlebot3_remote.launch does, from the URDF), and
without base_scan SLAM and the arbiter cannot place a scan."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped

from tb_common.burger import static_transforms
from tb_common.config import ConfigError, from_dict


@dataclass(frozen=True)
class BurgerTfConfig:
    """burger_tf's private parameters (~name): the frames, as the robot's bringup names them."""

    base_frame: str = "base_footprint"
    base_link_frame: str = "base_link"
    scan_frame: str = "base_scan"


def messages(config: BurgerTfConfig, stamp: rospy.Time) -> list[TransformStamped]:
    out = []
    for parent, child, (x, y, z) in static_transforms(config.base_frame, config.base_link_frame, config.scan_frame):
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id, t.child_frame_id = parent, child
        t.transform.translation.x, t.transform.translation.y, t.transform.translation.z = x, y, z
        t.transform.rotation.w = 1.0
        out.append(t)
    return out


def main() -> int:
    rospy.init_node("burger_tf")
    try:
        config = from_dict(BurgerTfConfig, rospy.get_param("~", {}), source=rospy.get_name(), prefix="~")
    except ConfigError as exc:
        rospy.logfatal(f"burger_tf: {exc}")
        print(f"burger_tf: {exc}", file=sys.stderr)
        return 2
    broadcaster = tf2_ros.StaticTransformBroadcaster()
    broadcaster.sendTransform(messages(config, rospy.Time.now()))
    rospy.loginfo(
        "burger_tf: %s -> %s -> %s (the URDF's offsets)", config.base_frame, config.base_link_frame, config.scan_frame
    )
    rospy.spin()
    return 0
