#!/usr/bin/env python3
"""A training run recorded with record:=true: the closed bag is readable by `rosbag info` and by the rosbags-based
analysis, which rebuilds exactly the node's metrics.csv; the open (.active) bag of a running recording reads too."""

import subprocess
import tempfile
import threading
import unittest
from pathlib import Path

import rospy
import rostest
from agent_wait import wait_for_episodes
from rosgraph_msgs.msg import Log

from tb_bringup import analyze, views
from tb_bringup.bags import read_episodes
from tb_dql_agent.metrics import FIELDS

EPISODES = 3


class TestRecord(unittest.TestCase):
    def test_recorded_bag(self) -> None:
        rospy.init_node("test_record")
        status: list[str] = []
        rospy.Subscriber("/rosout", Log, lambda m: status.append(m.msg) if m.name == "/dql_agent" else None)
        out = Path(rospy.get_param("~out"))
        bag = out / "run.bag"
        csv_path = out / "metrics.csv"
        self.assertTrue(wait_for_episodes(out, EPISODES), "the agent node did not finish its episodes")
        threading.Event().wait(1.0)  # let the recorder write the last metrics message
        lines = [s for s in status if s.startswith(f"episode {EPISODES}:")]
        self.assertTrue(lines, f"expected a status line for episode {EPISODES}, got {status[-3:]}")
        self.assertRegex(
            lines[0], r"goals \d+ \(total \d+\) .* eps [\d.]+ .* takeovers 0 \(DWA steps 0, goals 0\) steps/s \d+"
        )

        active = Path(str(bag) + ".active")
        self.assertTrue(active.exists(), "a running recording writes BAG.active")
        rows, report = read_episodes(active, FIELDS)
        self.assertTrue(report.warnings, "an open bag has no index yet: expected a warning")
        self.assertLessEqual(len(rows), EPISODES)

        subprocess.run(["rosnode", "kill", "/bag_recorder"], capture_output=True, timeout=30)
        for _ in range(300):
            if bag.exists() and not active.exists():
                break
            threading.Event().wait(0.1)
        self.assertTrue(bag.exists(), "stopping the recorder should close the bag")

        info = subprocess.run(["rosbag", "info", str(bag)], capture_output=True, text=True, timeout=60)
        self.assertEqual(info.returncode, 0, info.stderr)
        for topic in ("/scan", "/odom", "/cmd_vel", "/dql/episode_metrics", "/goal", "/tf"):
            self.assertIn(topic, info.stdout)

        with tempfile.TemporaryDirectory() as tmp:
            self.assertEqual(analyze.main([str(bag), "-o", tmp]), 0)
            rebuilt = (Path(tmp) / "00_run_episodes.csv").read_text()
            self.assertTrue((Path(tmp) / "fig4.png").exists())
            # rviz-free views of the recorded episode: frames and a GIF from the bag alone
            self.assertEqual(
                views.main([str(bag), "--world", "arena_4x4", "--episode", "2", "--every", "20", "-o", tmp, "--gif"]), 0
            )
            self.assertGreater(len(list(Path(tmp).glob("frame_*.png"))), 1)
            self.assertTrue((Path(tmp) / "episode.gif").stat().st_size > 0)
        self.assertEqual(rebuilt, csv_path.read_text())


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "record", TestRecord)
