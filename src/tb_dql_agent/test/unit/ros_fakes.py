"""Messages built in the test, and stand-ins for what tb_dql_agent.ros.graph connects (publishers, the tf buffer,
a lockstep robot), so the agent's ROS side runs under pytest without a master."""

from __future__ import annotations

import math
from collections.abc import Callable

import rospy
import tf2_ros
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from tb_common.se2 import quaternion_from_yaw
from tb_dql_agent.ros.sync import StreamSync
from tb_msgs.msg import ArbiterState, Collision

BEAMS = 360
PERIOD = 0.2  # the simulator's control period (s)


def stamp(t: float) -> rospy.Time:
    return rospy.Time.from_sec(t)


def scan(t: float, beams: int = BEAMS, value: float = 1.0) -> LaserScan:
    msg = LaserScan()
    msg.header.stamp, msg.header.frame_id = stamp(t), "base_scan"
    msg.ranges = [value] * beams
    msg.angle_min, msg.angle_increment = 0.0, 2 * math.pi / max(beams, 1)  # a full turn, as the LDS-01 and LDS-02
    return msg


def odom(t: float, x: float = 0.0, y: float = 0.0, yaw: float = 0.0, frame: str = "odom") -> Odometry:
    msg = Odometry()
    msg.header.stamp, msg.header.frame_id, msg.child_frame_id = stamp(t), frame, "base_footprint"
    msg.pose.pose.position.x, msg.pose.pose.position.y = x, y
    o = msg.pose.pose.orientation
    o.x, o.y, o.z, o.w = quaternion_from_yaw(yaw)
    return msg


def contact(t: float, collided: bool = False) -> Collision:
    msg = Collision()
    msg.header.stamp, msg.collided = stamp(t), collided
    return msg


CONTROLLERS = {"dqn": ArbiterState.DQN, "dwa": ArbiterState.DWA, "recovery": ArbiterState.RECOVERY,
               "drive_home": ArbiterState.DRIVE_HOME, "stop": ArbiterState.STOP,
               "held": ArbiterState.HELD}  # fmt: skip


def decision(t: float, controller: str = "dqn", v: float = 0.0, w: float = 0.0, reason: str = "") -> ArbiterState:
    msg = ArbiterState()
    msg.header.stamp, msg.controller, msg.reason = stamp(t), CONTROLLERS[controller], reason
    msg.cmd.linear.x, msg.cmd.angular.z = v, w
    return msg


def transform(parent: str, child: str, x: float, y: float, yaw: float) -> TransformStamped:
    t = TransformStamped()
    t.header.frame_id, t.child_frame_id = parent, child
    t.transform.translation.x, t.transform.translation.y = x, y
    r = t.transform.rotation
    r.x, r.y, r.z, r.w = quaternion_from_yaw(yaw)
    return t


class StubTfBuffer:
    """tf2_ros.Buffer's lookup_transform over a fixed table; a missing pair raises as tf does."""

    def __init__(self, transforms: dict[tuple[str, str], TransformStamped] | None = None):
        self.transforms = dict(transforms or {})
        self.lookups = 0

    def lookup_transform(self, target: str, source: str, when: rospy.Time) -> TransformStamped:
        self.lookups += 1
        if (target, source) not in self.transforms:
            raise tf2_ros.LookupException(f'"{target}" passed to lookupTransform argument target_frame does not exist')
        return self.transforms[(target, source)]


class FakePublisher:
    def __init__(self, on_publish: Callable[[object], None] | None = None, connections: int = 1):
        self.sent: list[object] = []
        self.on_publish, self.connections = on_publish, connections

    def publish(self, msg: object) -> None:
        self.sent.append(msg)
        if self.on_publish is not None:
            self.on_publish(msg)

    def get_num_connections(self) -> int:
        return self.connections


class LockstepRobot:
    """The simulator in lockstep as the agent sees it: each command advances one period and answers with odometry,
    contact, the arbiter's decision on that command (stamped with the scan it answered) and the scan, in the
    simulator's order. `decide(k)` is the arbiter's controller for the k-th command (0-based); from the command
    numbered `collide_at` on, the robot is in contact."""

    def __init__(
        self,
        streams: StreamSync,
        decide: Callable[[int], str] | None = None,
        collide_at: int | None = None,
        t0: float = PERIOD,
    ):
        self.streams, self.decide, self.collide_at = streams, decide, collide_at
        self.t, self.x, self.commands = t0, 0.0, 0
        self.controllers: list[str] = []
        self.publish_observation()

    def publish_observation(self) -> None:
        self.streams.on_odom(odom(self.t, x=self.x))
        self.streams.on_contact(contact(self.t, self.collide_at is not None and self.commands > self.collide_at))
        self.streams.on_scan(scan(self.t), stamp(self.t))

    def on_cmd(self, msg: Twist) -> None:
        answered = self.t
        controller = self.decide(self.commands) if self.decide else "dqn"
        self.controllers.append(controller)
        self.commands += 1
        if controller == "held":  # a person drives it back (teleop): whatever the DQN asked
            self.x -= 0.01
        elif controller != "stop":
            self.x += msg.linear.x * PERIOD
        self.t = round(self.t + PERIOD, 9)
        if self.decide is not None:
            v = 0.0 if controller in ("stop", "held") else msg.linear.x
            self.streams.on_decision(decision(answered, controller, v, msg.angular.z, reason="no scan for 0.8 s"))
        self.publish_observation()


def close(a: float, b: float) -> bool:
    return math.isclose(a, b, abs_tol=1e-9)
