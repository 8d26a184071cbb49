"""A minimal lockstep client of stage_sim for the rostests: send a command, wait for the scan it produces."""

from __future__ import annotations

import threading

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan

from tb_common.se2 import yaw_from_quaternion as yaw_of


class SimClient:
    def __init__(self) -> None:
        self.cond = threading.Condition()
        self.scans: list[LaserScan] = []
        self.clock: list[int] = []
        self.truth: Odometry | None = None
        self.odom: Odometry | None = None
        self.cmd_pub = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        rospy.Subscriber("/scan", LaserScan, self._on_scan, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("/clock", Clock, self._on_clock, queue_size=1000)
        rospy.Subscriber("/odom", Odometry, self._on_odom, queue_size=100)
        rospy.Subscriber("/stage_sim/ground_truth", Odometry, self._on_truth, queue_size=100, tcp_nodelay=True)

    def _on_scan(self, msg: LaserScan) -> None:
        with self.cond:
            self.scans.append(msg)
            self.cond.notify_all()

    def _on_clock(self, msg: Clock) -> None:
        with self.cond:
            self.clock.append(msg.clock.to_nsec())

    def _on_odom(self, msg: Odometry) -> None:
        with self.cond:
            self.odom = msg
            self.cond.notify_all()

    def _on_truth(self, msg: Odometry) -> None:
        with self.cond:
            self.truth = msg
            self.cond.notify_all()

    def wait_ready(self, timeout: float = 30.0) -> None:
        """The latched first observation has arrived and the simulator listens to our commands."""
        with self.cond:
            if not self.cond.wait_for(lambda: self.scans and self.truth is not None, timeout):
                raise AssertionError("no latched /scan and ground truth from stage_sim")
        deadline = threading.Event()
        for _ in range(int(timeout / 0.05)):
            if self.cmd_pub.get_num_connections() > 0:
                return
            deadline.wait(0.05)
        raise AssertionError("stage_sim never subscribed to /cmd_vel")

    def step(self, v: float, w: float, timeout: float = 10.0) -> LaserScan:
        with self.cond:
            n = len(self.scans)
        msg = Twist()
        msg.linear.x, msg.angular.z = v, w
        self.cmd_pub.publish(msg)
        with self.cond:
            if not self.cond.wait_for(lambda: len(self.scans) > n, timeout):
                raise AssertionError(f"no /scan within {timeout} s after /cmd_vel ({v}, {w})")
            # The truth message is published before the scan of the same step.
            return self.scans[-1]

    def _caught_up(self) -> None:
        """Ground truth and odometry of the latest scan's instant: they travel on their own connections."""
        stamp = self.scans[-1].header.stamp
        ok = self.cond.wait_for(
            lambda: self.truth.header.stamp >= stamp and self.odom is not None and self.odom.header.stamp >= stamp, 10.0
        )
        if not ok:
            raise AssertionError(f"no ground truth/odometry stamped {stamp.to_sec():.2f}")

    def truth_pose(self) -> tuple[float, float, float]:
        with self.cond:
            self._caught_up()
            p = self.truth.pose.pose
        return p.position.x, p.position.y, yaw_of(p.orientation)

    def odom_position(self):
        with self.cond:
            self._caught_up()
            return self.odom.pose.pose.position
