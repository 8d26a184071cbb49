#!/usr/bin/env python3
"""A training run recorded with record:=true: the closed bag is readable by `rosbag info` and by the rosbags-based
analysis, which rebuilds exactly the node's metrics.csv; the open (.active) bag of a running recording reads too.
Also LZ4-compressed and split into parts (BAG_0.bag, ...), which the analysis reads as the one bag BAG."""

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
from tb_bringup.bags import bag_parts, read_episodes
from tb_dql_agent.metrics import FIELDS

EPISODES = 3


class TestRecord(unittest.TestCase):
    def test_recorded_bag(self) -> None:
        rospy.init_node("test_record")
        status: list[str] = []
        rospy.Subscriber("/rosout", Log, lambda m: status.append(m.msg) if m.name == "/dql_agent" else None)
        out = Path(rospy.get_param("~out"))
        lz4, split = bool(rospy.get_param("~lz4")), bool(rospy.get_param("~split"))
        bag = out / "run.bag"
        csv_path = out / "metrics.csv"
        self.assertTrue(wait_for_episodes(out, EPISODES), "the agent node did not finish its episodes")
        threading.Event().wait(1.0)  # let the recorder write the last metrics message
        lines = [s for s in status if s.startswith(f"episode {EPISODES}:")]
        self.assertTrue(lines, f"expected a status line for episode {EPISODES}, got {status[-3:]}")
        self.assertRegex(
            lines[0], r"goals \d+ \(total \d+\) .* eps [\d.]+ .* takeovers 0 \(DWA steps 0, goals 0\) steps/s \d+"
        )

        parts = bag_parts(bag)
        self.assertTrue(parts, "no bag")
        active = parts[-1] if split else Path(str(bag) + ".active")
        self.assertTrue(active.exists() and active.name.endswith(".active"), "a running recording writes BAG.active")
        if not split:
            rows, report = read_episodes(active, FIELDS)
            self.assertTrue(report.warnings, "an open bag has no index yet: expected a warning")
            self.assertLessEqual(len(rows), EPISODES)

        subprocess.run(["rosnode", "kill", "/bag_recorder"], capture_output=True, timeout=30)
        for _ in range(300):
            if bag_parts(bag) and not active.exists():
                break
            threading.Event().wait(0.1)
        parts = bag_parts(bag)
        self.assertTrue(parts and not any(p.name.endswith(".active") for p in parts), "the recorder left a bag open")
        if split:
            self.assertGreater(len(parts), 1, f"one part only: {parts}")
            self.assertEqual([p.name for p in parts], [f"run_{i}.bag" for i in range(len(parts))])
        else:
            self.assertEqual(parts, [bag])

        info = subprocess.run(["rosbag", "info", *map(str, parts)], capture_output=True, text=True, timeout=60)
        self.assertEqual(info.returncode, 0, info.stderr)
        for topic in ("/scan", "/odom", "/cmd_vel", "/dql/episode_metrics", "/dql/step", "/goal", "/tf", "/rosout"):
            self.assertIn(topic, info.stdout)
        self.assertEqual("lz4" in info.stdout, lz4, info.stdout[:400])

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
