#!/usr/bin/env python3
"""Assisted training through the ROS graph reproduces the in-process AssistEnv run of the same seed and config,
episode by episode, takeovers and drives home included."""

import csv
import json
import threading
import unittest
from pathlib import Path

import rospy
import rostest
from agent_wait import assert_same_rows, wait_for_episodes

from tb_bringup.assist_train import AssistRun, trainer_for
from tb_dql_agent.config import load_config

EPISODES = 3


class TestAssistMatchesInProcess(unittest.TestCase):
    def test_same_metrics(self) -> None:
        rospy.init_node("test_assist_matches_in_process")
        out = Path(rospy.get_param("~out"))
        last = wait_for_episodes(out, EPISODES, timeout=180.0)
        self.assertTrue(last, "the agent node did not finish its episodes")
        with open(out / "metrics.csv") as f:
            ros_rows = list(csv.DictReader(f))
        self.assertEqual(len(ros_rows), EPISODES)

        config = load_config(rospy.get_param("/dql_agent/config"), rospy.get_param("/dql_agent/overrides"))
        run = AssistRun(
            seed=config.run.seed,
            episodes=EPISODES,
            takeover_distance=float(rospy.get_param("/dwa_arbiter/takeover_distance")),
            noise=rospy.get_param("~noise"),
            world=config.run.world,
            method=config.exploration.method,
            home=tuple(rospy.get_param("/dql_agent/home", (0.0, 0.0))),
        )
        trainer = trainer_for(config, run)
        for _ in range(EPISODES):
            trainer.run_episode()
        assert_same_rows(self, ros_rows, trainer.metrics)
        # the arbiter drove: takeovers happened, on both paths alike
        self.assertGreater(sum(m.takeovers for m in trainer.metrics), 0)
        self.assertGreater(sum(m.assisted_steps for m in trainer.metrics), 0)
        self.assertEqual(trainer.env.home.target, run.home)
        # and the drives home went the same way (the agent node's record)
        resets_path = out / "resets.json"  # written after the last episode's metrics
        for _ in range(100):
            if resets_path.exists():
                break
            threading.Event().wait(0.1)
        resets = json.loads(resets_path.read_text())
        records = trainer.env.records
        self.assertEqual(resets["drive_home"], sum(r.drive_home_attempts for r in records))
        self.assertEqual(resets["failed"], sum(r.drive_home_failures for r in records))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "assist_matches_in_process", TestAssistMatchesInProcess)
