#!/usr/bin/env python3
"""Realtime mode: a single /cmd_vel drives the robot until the 0.5 s (sim) timeout stops it; /clock is monotonic."""

import itertools
import math
import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sim_client import SimClient


class TestRealtime(unittest.TestCase):
    def test_cmd_vel_timeout_stops_the_robot(self) -> None:
        rospy.init_node("test_realtime")
        c = SimClient()
        c.wait_ready()
        x0, y0, _ = c.truth_pose()
        cmd = Twist()
        cmd.linear.x = 0.2
        c.cmd_pub.publish(cmd)
        t_sent = rospy.get_time()
        while rospy.get_time() < t_sent + 2.0:  # sim time: the simulator owns the clock
            threading.Event().wait(0.01)
        x1, y1, _ = c.truth_pose()
        moved = math.hypot(x1 - x0, y1 - y0)
        # 0.5 s of driving at 0.2 m/s, give or take one 0.2 s period at either end; then stopped.
        self.assertGreater(moved, 0.2 * 0.3)
        self.assertLess(moved, 0.2 * 0.9)
        threading.Event().wait(0.5)
        self.assertAlmostEqual(math.hypot(*(a - b for a, b in zip(c.truth_pose()[:2], (x1, y1), strict=True))), 0.0)
        with c.cond:
            clock = list(c.clock)
        self.assertGreater(len(clock), 100)
        self.assertTrue(all(b >= a for a, b in itertools.pairwise(clock)), "/clock went backwards")


if __name__ == "__main__":
    rostest.rosrun("tb_stage_sim", "realtime", TestRealtime)
