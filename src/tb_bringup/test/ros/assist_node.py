#!/usr/bin/env python3
"""Training behind the arbiter: episodes finish, the DWA drives some steps, the robot is driven home in between."""

import threading
import unittest
from pathlib import Path

import rospy
import rostest

from tb_msgs.msg import ArbiterState, DwaCandidates, EpisodeMetrics


class TestAssist(unittest.TestCase):
    def test_assisted_training(self) -> None:
        rospy.init_node("test_assist")
        metrics: list[EpisodeMetrics] = []
        states: list[ArbiterState] = []
        rospy.Subscriber("/dql/episode_metrics", EpisodeMetrics, metrics.append)
        rospy.Subscriber("/dwa/state", ArbiterState, states.append)
        candidates: list[DwaCandidates] = []
        rospy.Subscriber("/dwa/candidates", DwaCandidates, candidates.append)
        live = Path(rospy.get_param("~out")) / "view" / "live.png"
        if live.exists():
            live.unlink()
        for _ in range(2500):  # wall time: 250 s
            if metrics and metrics[-1].episode == 3:
                break
            threading.Event().wait(0.1)
        self.assertTrue(metrics and metrics[-1].episode == 3, "three episodes did not finish")
        self.assertGreater(sum(m.assisted_steps for m in metrics), 0, "the DWA never drove")
        controllers = {s.controller for s in states}
        self.assertIn(ArbiterState.DQN, controllers)
        self.assertIn(ArbiterState.DRIVE_HOME, controllers, "no drive home between episodes")
        self.assertFalse(any(s.controller == ArbiterState.STOP for s in states[5:]), "the arbiter stopped the robot")
        # The DWA's arcs go out while it drives, and the live view draws frames of the running graph.
        self.assertTrue(candidates, "no dwa/candidates while the DWA drove")
        self.assertTrue(all(len(c.v) == len(c.w) == len(c.admissible) > 0 for c in candidates))
        self.assertTrue(any(c.best >= 0 for c in candidates))
        for _ in range(50):  # wall time: one frame per second
            if live.exists():
                break
            threading.Event().wait(0.1)
        self.assertTrue(live.exists(), f"live_view wrote no {live}")
        self.assertEqual(live.read_bytes()[:8], b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "assist", TestAssist)
