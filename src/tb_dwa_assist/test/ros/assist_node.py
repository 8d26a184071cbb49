#!/usr/bin/env python3
"""Training behind the arbiter: episodes finish, the DWA drives some steps, the robot is driven home in between."""

import threading
import unittest

import rospy
import rostest

from tb_msgs.msg import ArbiterState, EpisodeMetrics


class TestAssist(unittest.TestCase):
    def test_assisted_training(self) -> None:
        rospy.init_node("test_assist")
        metrics: list[EpisodeMetrics] = []
        states: list[ArbiterState] = []
        rospy.Subscriber("/dql/episode_metrics", EpisodeMetrics, metrics.append)
        rospy.Subscriber("/dwa/state", ArbiterState, states.append)
        for _ in range(2500):  # wall time: 250 s
            if metrics and metrics[-1].episode == 3:
                break
            threading.Event().wait(0.1)
        self.assertTrue(metrics and metrics[-1].episode == 3, "three episodes did not finish")
        self.assertGreater(sum(m.assisted_steps for m in metrics), 0, "the DWA never drove")
        controllers = {s.controller for s in states}
        self.assertIn("dqn", controllers)
        self.assertIn("drive_home", controllers, "no drive home between episodes")
        self.assertFalse(any(s.controller == "stop" for s in states[5:]), "the arbiter stopped the robot")


if __name__ == "__main__":
    rostest.rosrun("tb_dwa_assist", "assist", TestAssist)
