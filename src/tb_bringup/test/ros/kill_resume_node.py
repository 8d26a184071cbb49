#!/usr/bin/env python3
"""kill -9 of the agent node mid-episode during ROS training loses at most that episode, and nothing is doubled."""

import csv
import os
import shutil
import signal
import threading
import unittest
from pathlib import Path

import rospy
import rostest

from tb_common.ros.graph import node_pid
from tb_dql_agent.checkpoint import load_checkpoint
from tb_msgs.msg import EpisodeMetrics

EPISODES = 5


def wait(condition, seconds: float) -> bool:
    for _ in range(int(seconds * 10)):  # wall time: lockstep sim time stands still while the agent is down
        if condition():
            return True
        threading.Event().wait(0.1)
    return False


class TestKillResume(unittest.TestCase):
    def test_kill_9_mid_episode_then_resume(self) -> None:
        rospy.init_node("test_kill_resume")
        out = Path(rospy.get_param("~out"))
        metrics: list[EpisodeMetrics] = []
        rospy.Subscriber("/dql/episode_metrics", EpisodeMetrics, metrics.append)
        self.assertTrue(wait(lambda: any(m.episode == 2 for m in metrics), 120), "episode 2 never finished")
        first = node_pid("/dql_agent", "/test_kill_resume")
        self.assertIsNotNone(first)
        threading.Event().wait(0.3)  # into episode 3 (or later): killed between checkpoints
        os.kill(first, signal.SIGKILL)
        reported = max(m.episode for m in metrics)
        saved = out / "checkpoint.pt"
        shutil.copy(saved, out / "at_kill.pt")  # what the respawned node resumes from
        at_kill = len(load_checkpoint(out / "at_kill.pt")["metrics"])
        self.assertGreaterEqual(at_kill, reported - 1, "more than the current episode would be lost")

        self.assertTrue(
            wait(lambda: (p := node_pid("/dql_agent", "/test_kill_resume")) is not None and p != first, 60),
            "the agent was not respawned",
        )
        done = wait(lambda: any(m.episode == EPISODES for m in metrics), 150)
        self.assertTrue(done, f"the respawned agent did not reach episode {EPISODES}")
        self.assertTrue(wait(lambda: len(load_checkpoint(saved)["metrics"]) == EPISODES, 20))
        with open(out / "metrics.csv") as f:
            episodes = [int(r["episode"]) for r in csv.DictReader(f)]
        self.assertEqual(episodes, list(range(1, EPISODES + 1)), "episodes missing or doubled in metrics.csv")
        # The resumed process counts on from the checkpoint: env steps keep adding up across the kill.
        rows = load_checkpoint(saved)["metrics"]
        self.assertEqual(rows[-1]["env_steps"], sum(r["steps"] for r in rows))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "kill_resume", TestKillResume)
