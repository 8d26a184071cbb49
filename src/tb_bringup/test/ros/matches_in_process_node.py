#!/usr/bin/env python3
"""Training through the ROS graph reproduces the in-process run of the same seed and config, episode by episode."""

import csv
import math
import unittest
from pathlib import Path

import rospy
import rostest
from agent_wait import assert_same_rows, wait_for_episodes

from tb_bringup.train import build
from tb_dql_agent.config import load_config
from tb_stage_sim.config import default_sim_config_path, load_sim_config

EPISODES = 4


class TestRosMatchesInProcess(unittest.TestCase):
    def test_same_metrics(self) -> None:
        rospy.init_node("test_ros_matches_in_process")
        out = Path(rospy.get_param("~out"))
        csv_path = out / "metrics.csv"
        last = wait_for_episodes(out, EPISODES)
        self.assertTrue(last, "the agent node did not finish its episodes")
        with open(csv_path) as f:
            ros_rows = list(csv.DictReader(f))
        self.assertEqual(len(ros_rows), EPISODES)

        # the agent's training config: its file and the one mapping over it (the launch arguments are in it)
        config = load_config(rospy.get_param("/dql_agent/config"), rospy.get_param("/dql_agent/overrides"))
        self.assertEqual((config.run.seed, config.run.episodes, config.exploration.method), (3, EPISODES, "dynamic"))

        sim_config = load_sim_config(default_sim_config_path())
        trainer = build(config, sim_config)
        for _ in range(EPISODES):
            trainer.run_episode()
        assert_same_rows(self, ros_rows, trainer.metrics)
        self.assertEqual(last[-1].total_goals, trainer.metrics[-1].total_goals)
        self.assertGreater(sum(m.steps for m in trainer.metrics), 4 * 10)
        self.assertFalse(math.isnan(trainer.metrics[-1].loss), "the agent learned nothing")


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "ros_matches_in_process", TestRosMatchesInProcess)
