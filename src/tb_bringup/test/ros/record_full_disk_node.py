#!/usr/bin/env python3
"""A recorder whose disk fills mid-run: training is not disturbed, and the episodes in the bag it left are exactly
the first ones of metrics.csv, read with a warning."""

import csv
import os
import threading
import unittest
from pathlib import Path

import rospy
import rostest
from agent_wait import wait_for_episodes

from tb_bringup.bags import BagError, read_episodes
from tb_dql_agent.metrics import FIELDS

EPISODES = 4


class TestRecordFullDisk(unittest.TestCase):
    def test_a_full_disk_stops_only_the_recording(self) -> None:
        rospy.init_node("test_record_full_disk")
        out = Path(rospy.get_param("~out"))
        self.assertTrue(wait_for_episodes(out, EPISODES), "training did not reach its last episode")
        threading.Event().wait(1.0)
        bags = [p for p in (out / "run.bag", out / "run.bag.active") if p.exists()]
        self.assertTrue(bags, "the recorder wrote nothing at all")
        self.assertLessEqual(bags[0].stat().st_size, 300000, "the file-size limit did not apply")
        # the recorder's own end is said in its log: rosbag itself stops without a word
        log_dir = Path(os.environ.get("ROS_LOG_DIR") or Path(os.environ["ROS_HOME"]) / "log") / rospy.get_param(
            "/run_id"
        )
        said = "\n".join(p.read_text(errors="replace") for p in log_dir.glob("bag_recorder*.log"))
        self.assertIn("rosbag record stopped on its own", said, f"no word from the recorder in {log_dir}")
        with open(out / "metrics.csv") as f:
            written = list(csv.DictReader(f))
        try:
            rows, report = read_episodes(bags[0], FIELDS)
        except BagError as exc:  # the disk filled before the first episode's message
            self.assertIn(str(bags[0]), str(exc))
            return
        self.assertLess(len(rows), EPISODES, "the limit should have cut the recording short")
        self.assertTrue(report.warnings, "a cut bag must come with a warning")
        for got, want in zip(rows, written, strict=False):
            self.assertEqual(int(got["episode"]), int(want["episode"]))
            self.assertEqual(int(got["steps"]), int(want["steps"]))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "record_full_disk", TestRecordFullDisk)
