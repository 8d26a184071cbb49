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
        self.assertGreater(len(probe.odom), len(slam) + 20, "SLAM started with the robot: the test needs it late")
        rms = np.sqrt(np.mean(slam[10:] ** 2))
        rospy.loginfo("localization test: rms %.3f m, odometry max drift %.3f m", rms, odom.max())
        self.assertGreater(odom.max(), 0.1)
        self.assertLess(rms, 0.06)
        for m in probe.maps:  # /map stays the served one
            self.assertEqual((m.info.width, m.info.height), (79, 59))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "localization", TestLocalization)
