#!/usr/bin/env python3
"""Training through the ROS graph reproduces the in-process run of the same seed and config, episode by episode,
and step by step on /dql/step (and ROBOTIS's /get_action and /result)."""

import csv
import math
import time
import unittest
from pathlib import Path

import rospy
import rostest
from agent_wait import assert_same_rows, wait_for_episodes
from std_msgs.msg import Float32MultiArray

from tb_bringup.train import build
from tb_dql_agent.config import load_config
from tb_msgs.msg import AgentStep
from tb_stage_sim.config import default_sim_config_path, load_sim_config

EPISODES = 4


class TestRosMatchesInProcess(unittest.TestCase):
    def test_same_metrics(self) -> None:
        rospy.init_node("test_ros_matches_in_process")
        steps: list[AgentStep] = []
        actions: list[Float32MultiArray] = []
        results: list[Float32MultiArray] = []
        rospy.Subscriber("/dql/step", AgentStep, steps.append)
        rospy.Subscriber("/get_action", Float32MultiArray, actions.append)
        rospy.Subscriber("/result", Float32MultiArray, results.append)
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
        local = []
        trainer.on_step = local.append
        for _ in range(EPISODES):
            trainer.run_episode()
        assert_same_rows(self, ros_rows, trainer.metrics)
        # The last episode step by step (the subscribers may have joined after the first steps went out).
        time.sleep(1.0)  # wall: in lockstep the clock stands still once training is done
        graph = [s for s in steps if s.episode == EPISODES]
        mine = [s for s in local if s.episode == EPISODES]
        self.assertEqual([s.step for s in graph], list(range(1, trainer.metrics[-1].steps + 1)))
        self.assertEqual(
            [(s.action, s.credited, s.reward) for s in graph], [(s.action, s.credited, s.reward) for s in mine]
        )
        self.assertEqual(graph[-1].episode_return, trainer.metrics[-1].episode_return)
        robotis = actions[-len(mine) :]
        self.assertEqual([a.data[0] for a in robotis], [float(s.action) for s in mine])
        self.assertAlmostEqual(results[-1].data[0], trainer.metrics[-1].episode_return, places=3)
        self.assertEqual(last[-1].total_goals, trainer.metrics[-1].total_goals)
        self.assertGreater(sum(m.steps for m in trainer.metrics), 4 * 10)
        self.assertFalse(math.isnan(trainer.metrics[-1].loss), "the agent learned nothing")


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "ros_matches_in_process", TestRosMatchesInProcess)
