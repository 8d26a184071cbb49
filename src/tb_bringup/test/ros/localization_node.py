#!/usr/bin/env python3
"""Localization on a given map keeps tf map -> base_footprint on the ground truth while odometry drifts, also when
it starts after the robot has moved, and publishes no map of its own."""

import unittest

import numpy as np
import rospy
import rostest
from slam_probe import SlamProbe


class TestLocalization(unittest.TestCase):
    def test_tracks_the_robot_on_the_map(self) -> None:
        rospy.init_node("test_localization")
        probe = SlamProbe()
        self.assertTrue(probe.wait_node_gone("/explorer", 200.0), "the explorer did not finish its tour")
        slam, odom = probe.errors("map")
        self.assertGreater(len(slam), 150)
        # The test starts late itself on a loaded machine, so "late" is judged on where the robot was, not on counts.
        first = probe.first_tracked("map")
        self.assertIsNotNone(first)
        moved = np.hypot(first[0], first[1])  # from maze_physical's start pose (0, 0)
        rospy.loginfo("localization test: SLAM began %.2f m from the start", moved)
        self.assertGreater(moved, 0.1, "SLAM started before the robot moved: the test needs it late")
        rms = np.sqrt(np.mean(slam[10:] ** 2))
        rospy.loginfo("localization test: rms %.3f m, odometry max drift %.3f m", rms, odom.max())
        self.assertGreater(odom.max(), 0.1)
        self.assertLess(rms, 0.06)
        for m in probe.maps:  # /map stays the served one
            self.assertEqual((m.info.width, m.info.height), (79, 59))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "localization", TestLocalization)
