#!/usr/bin/env python3
"""slam_node logs bad scans (no tf for their frame, changed beam count, unusable fields, NaN ranges, out of order)
and keeps mapping on the next good one."""

import math
import subprocess
import threading
import time
import unittest

import rospy
import rostest
import tf2_ros
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import OccupancyGrid
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Float64

from tb_stage_sim.config import SimConfig
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import load_world


class TestBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_slam_bad_input")
        cls.logs: list[str] = []
        cls.updates = 0
        cls.cond = threading.Condition()
        rospy.Subscriber("/rosout", Log, cls.on_log, queue_size=100)
        rospy.Subscriber("slam/entropy", Float64, cls.on_entropy, queue_size=100)
        cls.maps: list[OccupancyGrid] = []
        rospy.Subscriber("map", OccupancyGrid, cls.maps.append, queue_size=5)
        cls.scan_pub = rospy.Publisher("scan", LaserScan, queue_size=10)
        cls.tf = tf2_ros.TransformBroadcaster()
        static = tf2_ros.StaticTransformBroadcaster()
        mount = TransformStamped()
        mount.header.stamp = rospy.Time.now()
        mount.header.frame_id, mount.child_frame_id = "base_footprint", "base_scan"
        mount.transform.translation.x, mount.transform.rotation.w = -0.032, 1.0
        static.sendTransform(mount)
        cls.ranges = list(Simulator(load_world("arena_4x4"), SimConfig()).scan())
        while cls.scan_pub.get_num_connections() == 0:
            time.sleep(0.05)

    @classmethod
    def on_log(cls, msg: Log) -> None:
        if msg.name == "/slam":
            with cls.cond:
                cls.logs.append(msg.msg)
                cls.cond.notify_all()

    @classmethod
    def on_entropy(cls, _msg: Float64) -> None:
        with cls.cond:
            cls.updates += 1
            cls.cond.notify_all()

    def send(self, ranges=None, frame="base_scan", increment=2 * math.pi / 360, tf=True, late=0.0) -> None:
        stamp = rospy.Time.now() - rospy.Duration(late)
        if tf:
            odom = TransformStamped()
            odom.header.stamp = stamp
            odom.header.frame_id, odom.child_frame_id = "odom", "base_footprint"
            odom.transform.rotation.w = 1.0
            self.tf.sendTransform(odom)
            time.sleep(0.05)
        scan = LaserScan()
        scan.header.stamp, scan.header.frame_id = stamp, frame
        scan.angle_min, scan.angle_increment = 0.0, increment
        scan.angle_max = 2 * math.pi
        scan.range_min, scan.range_max = 0.12, 3.5
        scan.ranges = self.ranges if ranges is None else ranges
        self.scan_pub.publish(scan)

    def good_scan_updates(self) -> bool:
        with self.cond:
            before = self.updates
        self.send()
        with self.cond:
            return self.cond.wait_for(lambda: self.updates > before, 10.0)

    def expect_log(self, text: str) -> None:
        with self.cond:
            ok = self.cond.wait_for(lambda: any(text in m for m in self.logs), 10.0)
        self.assertTrue(ok, f"expected a log containing {text!r}, got {self.logs[-5:]}")

    def test_bad_scans_are_logged_and_mapping_goes_on(self) -> None:
        self.send()  # the first scan starts the map; updates (and entropy) come from the second on
        self.assertTrue(self.good_scan_updates(), "a good scan should run a filter update")
        self.send(frame="nowhere")
        self.expect_log("nowhere")
        self.assertTrue(self.good_scan_updates())
        self.send(tf=False)  # a scan whose time has no odometry
        self.expect_log("no tf odom -> base_footprint")
        self.assertTrue(self.good_scan_updates())
        self.send(ranges=self.ranges[:359])
        self.expect_log("beam count changed from 360 to 359")
        self.send(increment=0.0)
        self.expect_log("angle_increment")
        self.send(ranges=[math.nan] * 100 + [math.inf] * 100 + [-1.0] * 100 + [0.0] * 60)
        self.assertTrue(self.good_scan_updates())
        self.send(tf=False, late=0.5)  # older than the last one, the clock going on: a late message
        self.expect_log("out of order, dropped")
        self.assertTrue(self.good_scan_updates(), "the node must keep mapping after bad scans")
        self.assertTrue(self.maps, "a map should have been published")
        self.assertNotIn("Traceback", "\n".join(self.logs))

    def test_a_mistyped_parameter_is_one_fatal_line(self) -> None:
        proc = subprocess.run(
            ["rosrun", "tb_slam", "slam_node", "__name:=slam_typo", "_tf_dealy:=0.05"],
            capture_output=True,
            text=True,
            timeout=60,
        )
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("unknown field(s) ['~tf_dealy']", proc.stderr)
        self.assertNotIn("Traceback", proc.stderr)


if __name__ == "__main__":
    rostest.rosrun("tb_slam", "slam_bad_input", TestBadInput)
