#!/usr/bin/env python3
"""Without a map the DWA plans on the scan alone; a scan or odometry older than 0.5 s (sim time) stops the robot; a
late scan is dropped; after the clock goes back (a restarted simulator) the arbiter starts over on the new time. Each
state goes on /diagnostics too: OK while a controller drives, ERROR with the reason while it stops the robot."""

import math
import threading
import unittest

import rospy
import rostest
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock, Log
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

from tb_msgs.msg import ArbiterState


class TestArbiterSensors(unittest.TestCase):
    def test_scan_only_then_stale(self) -> None:
        rospy.init_node("test_arbiter_sensors")
        clock_pub = rospy.Publisher("/clock", Clock, queue_size=10, latch=True)
        scan_pub = rospy.Publisher("/scan", LaserScan, queue_size=1, tcp_nodelay=True)
        odom_pub = rospy.Publisher("/odom", Odometry, queue_size=1, tcp_nodelay=True)
        tf_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
        cmd_pub = rospy.Publisher("/dql/cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
        cond = threading.Condition()
        states: list[ArbiterState] = []

        def on_state(m: ArbiterState) -> None:
            with cond:
                states.append(m)
                cond.notify_all()

        rospy.Subscriber("/dwa/state", ArbiterState, on_state)
        logs: list[str] = []

        def on_log(m: Log) -> None:
            if m.name == "/dwa_arbiter":
                with cond:
                    logs.append(m.msg)
                    cond.notify_all()

        rospy.Subscriber("/rosout", Log, on_log, queue_size=100)
        diagnostics: list[DiagnosticStatus] = []

        def on_diagnostics(m: DiagnosticArray) -> None:
            with cond:
                diagnostics.extend(st for st in m.status if st.name == "dwa_arbiter: control")
                cond.notify_all()

        rospy.Subscriber("/diagnostics", DiagnosticArray, on_diagnostics)

        def expect_diagnostic(level: int, text: str) -> None:
            with cond:
                ok = cond.wait_for(lambda: any(d.level == level and text in d.message for d in diagnostics), 5.0)
            self.assertTrue(
                ok, f"no /diagnostics level {level} with {text!r}: {[(d.level, d.message) for d in diagnostics]}"
            )

        def expect_log(text: str) -> None:
            with cond:
                ok = cond.wait_for(lambda: any(text in m for m in logs), 10.0)
            self.assertTrue(ok, f"expected a log containing {text!r}, got {logs[-5:]}")

        for pub in (scan_pub, odom_pub, cmd_pub):
            while pub.get_num_connections() == 0:
                threading.Event().wait(0.05)

        def at(t: float) -> rospy.Time:
            clock_pub.publish(Clock(clock=rospy.Time.from_sec(t)))
            threading.Event().wait(0.2)
            return rospy.Time.from_sec(t)

        stamp = at(10.0)
        tf = TransformStamped()
        tf.header.frame_id, tf.child_frame_id = "map", "base_footprint"
        tf.transform.rotation.w = 1.0
        tf_pub.publish(TFMessage([tf]))
        scan = LaserScan()
        scan.header.stamp, scan.header.frame_id = stamp, "base_scan"
        scan.angle_increment, scan.range_min, scan.range_max = 2 * math.pi / 360, 0.12, 3.5
        scan.ranges = [0.15 if i < 10 or i > 350 else 3.0 for i in range(360)]  # a wall 15 cm ahead
        odom = Odometry()
        odom.header.stamp = stamp
        odom.pose.pose.orientation.w = 1.0
        scan_pub.publish(scan)
        odom_pub.publish(odom)
        threading.Event().wait(0.5)

        def send() -> ArbiterState:
            with cond:
                n = len(states)
            msg = Twist()
            msg.linear.x = 0.15
            cmd_pub.publish(msg)
            with cond:
                self.assertTrue(cond.wait_for(lambda: len(states) > n, 10.0), "no decision")
                return states[-1]

        s = send()
        self.assertIn(s.controller, (ArbiterState.DWA, ArbiterState.RECOVERY), s.reason)
        self.assertLess(s.cmd.linear.x, 0.15)  # not straight on into the wall
        expect_diagnostic(DiagnosticStatus.OK, "dwa" if s.controller == ArbiterState.DWA else "recovery")
        at(11.0)  # a second later, nothing new
        s = send()
        self.assertEqual(s.controller, ArbiterState.STOP)
        self.assertIn("/scan", s.reason)
        self.assertEqual((s.cmd.linear.x, s.cmd.angular.z), (0.0, 0.0))
        expect_diagnostic(DiagnosticStatus.ERROR, s.reason)

        scan.header.stamp = odom.header.stamp = rospy.Time.from_sec(9.5)  # late: older than the last scan
        scan_pub.publish(scan)
        expect_log("out of order, dropped")

        stamp = at(2.0)  # the clock goes back: a restarted simulator
        scan.header.stamp = odom.header.stamp = stamp
        odom_pub.publish(odom)
        scan_pub.publish(scan)
        expect_log("went back in time")
        tf_pub.publish(TFMessage([tf]))
        threading.Event().wait(0.5)
        s = send()
        self.assertIn(s.controller, (ArbiterState.DWA, ArbiterState.RECOVERY), s.reason)
        self.assertEqual(s.header.stamp, stamp)


if __name__ == "__main__":
    rostest.rosrun("tb_dwa_assist", "arbiter_sensors", TestArbiterSensors)
