#!/usr/bin/env python3
"""Drive-home from five poses in maze_physical ends within tolerance of (0, 0), and its result names the scan its
closing stop answers."""

import math
import threading
import unittest

import actionlib
import rospy
import rostest
from geometry_msgs.msg import Pose2D
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from tb_msgs.msg import DriveHomeAction, DriveHomeGoal, DriveHomeResult
from tb_msgs.srv import Teleport

POSES = [(2.6, 1.9, 0.0), (1.6, 0.2, math.pi), (0.3, 1.8, -1.0), (2.9, 0.1, 1.5), (1.4, 1.0, 0.5)]


class TestDriveHome(unittest.TestCase):
    def test_from_five_poses(self) -> None:
        if not rospy.core.is_initialized():
            rospy.init_node("test_drive_home")
        rospy.wait_for_service("/stage_sim/teleport", 30.0)
        teleport = rospy.ServiceProxy("/stage_sim/teleport", Teleport)
        client = actionlib.SimpleActionClient("drive_home", DriveHomeAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)), "no drive_home action server")
        scans: list[rospy.Time] = []
        rospy.Subscriber("scan", LaserScan, lambda m: scans.append(m.header.stamp))
        for x, y, yaw in POSES:
            self.assertTrue(teleport(Pose2D(x, y, yaw)).success)
            goal = DriveHomeGoal(target=Pose2D(0.0, 0.0, 0.0), tolerance=0.1, timeout=120.0)
            client.send_goal(goal)
            self.assertTrue(self._wait(client), "no result")
            result = self._result(client)
            truth = rospy.wait_for_message("/stage_sim/ground_truth", Odometry, timeout=10.0).pose.pose.position
            self.assertTrue(result.success, f"from ({x}, {y}): {result.outcome}, {result.distance:.2f} m left")
            self.assertLess(math.hypot(truth.x, truth.y), 0.15, f"from ({x}, {y}) ended at ({truth.x}, {truth.y})")
            # The result names the scan of the last decision; the drive's closing stop steps the simulator once more,
            # and the scan answering it is the one a next episode starts from.
            self.assertGreater(result.last_scan.to_sec(), 0.0, "no last_scan in the result")
            for _ in range(50):
                if scans and scans[-1] > result.last_scan:
                    break
                threading.Event().wait(0.1)
            self.assertGreater(scans[-1], result.last_scan, "no scan answered the drive's closing stop")

    def test_unreachable_target_is_refused(self) -> None:
        if not rospy.core.is_initialized():
            rospy.init_node("test_drive_home")
        client = actionlib.SimpleActionClient("drive_home", DriveHomeAction)
        self.assertTrue(client.wait_for_server(rospy.Duration(30.0)))
        truth = rospy.wait_for_message("/stage_sim/ground_truth", Odometry, timeout=10.0).pose.pose.position
        client.send_goal(DriveHomeGoal(target=Pose2D(9.0, 9.0, 0.0), tolerance=0.1, timeout=30.0))
        self.assertTrue(self._wait(client), "no result")
        result = self._result(client)
        self.assertEqual(result.outcome, DriveHomeResult.NO_PATH)
        # The failure says where the drive started (the robot has not moved) and what was driving.
        start = result.start
        self.assertLess(math.hypot(start.x - truth.x, start.y - truth.y), 0.1, f"start {start} vs truth {truth}")
        self.assertTrue(result.controller, "no controller in the result")

    def _result(self, client):
        """The status topic can report the end before the result message has arrived (two topics)."""
        import threading

        for _ in range(50):
            result = client.get_result()
            if result is not None:
                return result
            threading.Event().wait(0.1)
        self.fail("the goal ended but no result arrived within 5 s")

    def _wait(self, client) -> bool:
        import threading

        for _ in range(1800):  # wall time: 180 s per pose
            if client.get_state() not in (actionlib.GoalStatus.PENDING, actionlib.GoalStatus.ACTIVE):
                return True
            threading.Event().wait(0.1)
        return False


if __name__ == "__main__":
    rostest.rosrun("tb_dwa_assist", "drive_home", TestDriveHome)
