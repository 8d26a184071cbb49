"""The TurtleBot3 Burger's constants, from ROBOTIS's URDF (turtlebot3_burger.urdf.xacro), the OpenCR firmware
(turtlebot3_core: BURGER_MAX_LIN_VEL, BURGER_MAX_ANG_VEL; turtlebot3_motor_driver: BURGER_DXL_LIMIT_MAX_VELOCITY)
and the e-Manual's specifications."""

import math

RADIUS = 0.105  # m: the disc around base_footprint that holds the body (the costmap's robot_radius)
MAX_LINEAR = 0.22  # m/s
MAX_ANGULAR = 2.84  # rad/s
WHEEL_RADIUS = 0.033  # m (turtlebot3_bringup burger.yaml; Gazebo wheelDiameter 0.066)
WHEEL_SEPARATION = 0.160  # m
# The firmware clamps each wheel's goal to 265 units of the XL430's 0.229 rpm, each wheel on its own (so a clamped
# turn is also a different arc): 60.7 rpm on a 0.033 m wheel.
MAX_WHEEL = 265 * 0.229 * 2.0 * math.pi / 60.0 * WHEEL_RADIUS  # 0.2097 m/s
# base_footprint -> base_link, and base_link -> base_scan (the LDS mount)
BASE_LINK_Z = 0.010
SCAN_X, SCAN_Y, SCAN_Z = -0.032, 0.0, 0.172


def static_transforms(
    base: str = "base_footprint", base_link: str = "base_link", scan: str = "base_scan"
) -> list[tuple[str, str, tuple[float, float, float]]]:
    """The URDF's fixed joints as (parent, child, translation): what robot_state_publisher publishes for a Burger
    (base_joint and scan_joint; both without rotation)."""
    return [(base, base_link, (0.0, 0.0, BASE_LINK_Z)), (base_link, scan, (SCAN_X, SCAN_Y, SCAN_Z))]
