#!/usr/bin/env python3
"""The arbiter survives a malformed /map and NaN commands: zero velocity for those, service as usual after. A bad
parameter stops it at start with one line naming the key, what was expected and what was given."""

import math
import subprocess
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import OccupancyGrid
from sensor_msgs.msg import LaserScan

from tb_msgs.msg import ArbiterState


class TestArbiterBadInput(unittest.TestCase):
    def test_bad_map_and_nan_commands(self) -> None:
        rospy.init_node("test_arbiter_bad_input")
        cond = threading.Condition()
        states: list[ArbiterState] = []
        scans: list[LaserScan] = []

        def on_state(m: ArbiterState) -> None:
            with cond:
                states.append(m)
                cond.notify_all()

        def on_scan(m: LaserScan) -> None:
            with cond:
                scans.append(m)
                cond.notify_all()

        rospy.Subscriber("/dwa/state", ArbiterState, on_state)
        rospy.Subscriber("/scan", LaserScan, on_scan, tcp_nodelay=True)
        cmd_pub = rospy.Publisher("/dql/cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
        map_pub = rospy.Publisher("/map", OccupancyGrid, queue_size=1, latch=True)
        with cond:
            self.assertTrue(cond.wait_for(lambda: scans, 30.0))
        while cmd_pub.get_num_connections() == 0 or map_pub.get_num_connections() == 0:
            threading.Event().wait(0.05)
        bad = OccupancyGrid()
        bad.header.frame_id = "map"
        bad.info.width, bad.info.height, bad.info.resolution = 10, 10, 0.05
        bad.data = [0] * 7  # not width x height
        map_pub.publish(bad)
        bad.info.resolution, bad.data = 0.0, [0] * 100
        map_pub.publish(bad)
        threading.Event().wait(0.5)

        def send(v: float, w: float) -> ArbiterState:
            with cond:
                n = len(states)
            msg = Twist()
            msg.linear.x, msg.angular.z = v, w
            cmd_pub.publish(msg)
            with cond:
                self.assertTrue(cond.wait_for(lambda: len(states) > n, 10.0), "the arbiter stopped answering")
                return states[-1]

        for v, w in ((math.nan, 0.0), (0.1, math.inf)):
            s = send(v, w)
            self.assertEqual(s.controller, ArbiterState.STOP)
            self.assertEqual((s.cmd.linear.x, s.cmd.angular.z), (0.0, 0.0))
        s = send(0.15, 0.0)
        self.assertEqual(s.controller, ArbiterState.DQN)
        self.assertEqual(s.cmd.linear.x, 0.15)

    def test_a_bad_parameter_is_one_fatal_line(self) -> None:
        cases = [
            ("_takover_distance:=0.1", ["unknown parameter 'takover_distance'"]),
            ("_c2:=two", ["parameter 'c2'", "expected a number >= 0", "got 'two'"]),
            ("_takeover_distance:=-0.2", ["parameter 'takeover_distance'", ">= 0", "-0.2"]),
            ("_v_samples:=2.5", ["parameter 'v_samples'", "an integer"]),
            ("_unknown_cells:=maybe", ["'free' or 'occupied'", "'maybe'"]),
        ]
        for i, (arg, words) in enumerate(cases):
            # a name per case: private parameters stay on the parameter server after the node exits
            proc = subprocess.run(
                ["rosrun", "tb_dwa_assist", "dwa_arbiter", f"__name:=arbiter_bad_param_{i}", arg],
                capture_output=True,
                text=True,
                timeout=60,
            )
            self.assertEqual(proc.returncode, 2, f"{arg}: {proc.stdout} {proc.stderr}")
            fatal = [line for line in (proc.stdout + proc.stderr).splitlines() if "FATAL" in line]
            self.assertEqual(len(fatal), 1, proc.stdout + proc.stderr)
            for w in words:
                self.assertIn(w, fatal[0])


if __name__ == "__main__":
    rostest.rosrun("tb_dwa_assist", "arbiter_bad_input", TestArbiterBadInput)
