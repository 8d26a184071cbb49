"""What the rostests watch: ground truth, odometry, tf map -> base_footprint, /map and the other SLAM outputs."""

from __future__ import annotations

import threading
import time

import numpy as np
import rospy
import tf2_ros
from nav_msgs.msg import OccupancyGrid, Odometry

from tb_common.ros.graph import node_alive
from tb_common.se2 import yaw_from_quaternion


def pose_of(p) -> tuple[float, float, float]:
    return (p.position.x, p.position.y, yaw_from_quaternion(p.orientation))


class SlamProbe:
    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.truth: list[tuple[rospy.Time, tuple[float, float, float]]] = []
        self.odom: list[tuple[rospy.Time, tuple[float, float, float]]] = []
        self.maps: list[OccupancyGrid] = []
        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(600.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        rospy.Subscriber("stage_sim/ground_truth", Odometry, self.on_truth, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=100, tcp_nodelay=True)
        rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=5)

    def on_truth(self, msg: Odometry) -> None:
        with self.lock:
            self.truth.append((msg.header.stamp, pose_of(msg.pose.pose)))

    def on_odom(self, msg: Odometry) -> None:
        with self.lock:
            self.odom.append((msg.header.stamp, pose_of(msg.pose.pose)))

    def on_map(self, msg: OccupancyGrid) -> None:
        with self.lock:
            self.maps.append(msg)

    def wait_node_gone(self, name: str, timeout: float) -> bool:
        """True once node `name` has come and gone (wall time)."""
        seen, deadline = False, time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            if node_alive(name, rospy.get_name()):
                seen = True
            elif seen:
                return True
            time.sleep(0.2)
        return False

    def errors(self, frame: str = "map") -> tuple[np.ndarray, np.ndarray]:
        """Position errors vs ground truth of tf frame -> base_footprint and of raw /odom, at the same stamps."""
        with self.lock:
            truth = dict(self.truth)
            odom = list(self.odom)
        slam_err, odom_err = [], []
        for stamp, (ox, oy, _) in odom:
            if stamp not in truth:
                continue
            tx, ty, _ = truth[stamp]
            try:
                t = self.tf_buffer.lookup_transform(frame, "base_footprint", stamp).transform.translation
            except tf2_ros.TransformException:
                continue
            slam_err.append(np.hypot(t.x - tx, t.y - ty))
            odom_err.append(np.hypot(ox - tx, oy - ty))
        return np.array(slam_err), np.array(odom_err)

    def first_tracked(self, frame: str = "map") -> tuple[float, float, float] | None:
        """The ground-truth pose at the first /odom stamp for which tf frame -> base_footprint exists: where the robot
        was when SLAM's estimate began (independent of when this probe subscribed)."""
        with self.lock:
            truth = dict(self.truth)
            stamps = [stamp for stamp, _ in self.odom if stamp in truth]
        for stamp in stamps:
            try:
                self.tf_buffer.lookup_transform(frame, "base_footprint", stamp)
            except tf2_ros.TransformException:
                continue
            return truth[stamp]
        return None
