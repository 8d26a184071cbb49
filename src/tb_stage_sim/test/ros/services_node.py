#!/usr/bin/env python3
"""Reset, teleport and set_goal: the robot moves where asked, /clock never goes backwards."""

import itertools
import math
import unittest

import rospy
import rostest
from geometry_msgs.msg import Point, PointStamped, Pose2D
from sim_client import SimClient
from std_srvs.srv import Empty

from tb_msgs.srv import SetGoal, Teleport


class TestServices(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_services")
        cls.client = SimClient()
        cls.client.wait_ready()
        for name in ("/stage_sim/reset", "/stage_sim/teleport", "/stage_sim/set_goal"):
            rospy.wait_for_service(name, 30.0)
        cls.reset = rospy.ServiceProxy("/stage_sim/reset", Empty)
        cls.teleport = rospy.ServiceProxy("/stage_sim/teleport", Teleport)
        cls.set_goal = rospy.ServiceProxy("/stage_sim/set_goal", SetGoal)

    def test_reset_returns_to_spawn_and_clock_is_monotonic(self) -> None:
        c = self.client
        for _round in range(3):
            for _ in range(20):
                c.step(0.2, 0.3)
            x, y, _ = c.truth_pose()
            self.assertGreater(math.hypot(x, y), 0.3)
            with c.cond:
                before = c.scans[-1].header.stamp.to_nsec()
                n = len(c.scans)
            self.reset()
            with c.cond:
                self.assertTrue(c.cond.wait_for(lambda n=n: len(c.scans) > n, 10.0), "no scan after reset")
                after = c.scans[-1].header.stamp.to_nsec()
            self.assertGreater(after, before, "reset must not rewind time")
            x, y, yaw = c.truth_pose()
            self.assertAlmostEqual(x, 0.0, places=9)
            self.assertAlmostEqual(y, 0.0, places=9)
            self.assertAlmostEqual(yaw, 0.0, places=9)
            self.assertAlmostEqual(c.odom_position().x, 0.0, places=9)
        with c.cond:
            clock = list(c.clock)
        self.assertTrue(all(b >= a for a, b in itertools.pairwise(clock)), "/clock went backwards")

    def test_teleport(self) -> None:
        resp = self.teleport(Pose2D(2.6, 0.0, math.pi / 2))
        self.assertTrue(resp.success, resp.message)
        self.client.step(0.0, 0.0)
        x, y, yaw = self.client.truth_pose()
        self.assertAlmostEqual(x, 2.6, places=6)
        self.assertAlmostEqual(yaw, math.pi / 2, places=6)
        # Inside wall_a: refused with a reason, robot stays put.
        resp = self.teleport(Pose2D(1.0, 0.35, 0.0))
        self.assertFalse(resp.success)
        self.assertIn("not free", resp.message)
        self.assertAlmostEqual(self.client.truth_pose()[0], 2.6, places=6)

    def test_set_goal_is_published(self) -> None:
        self.assertTrue(self.set_goal(Point(1.5, 0.2, 0.0)).success)
        msg = rospy.wait_for_message("/stage_sim/goal", PointStamped, timeout=10.0)
        self.assertAlmostEqual(msg.point.x, 1.5)
        self.assertFalse(self.set_goal(Point(float("nan"), 0.0, 0.0)).success)


if __name__ == "__main__":
    rostest.rosrun("tb_stage_sim", "services", TestServices)
