#!/usr/bin/env python3
"""Bad commands never make the pose NaN; a bad world makes the node exit with one clear line."""

import math
import os
import subprocess
import unittest

import rospy
import rostest
from sim_client import SimClient


class TestBadInput(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_bad_input")
        cls.client = SimClient()
        cls.client.wait_ready()

    def test_nan_and_inf_commands_stop_the_robot(self) -> None:
        c = self.client
        c.step(0.2, 0.0)
        before = c.truth_pose()
        for v, w in ((float("nan"), 0.0), (0.1, float("inf")), (float("-inf"), float("nan"))):
            scan = c.step(v, w)
            pose = c.truth_pose()
            self.assertTrue(all(math.isfinite(p) for p in pose), f"pose became {pose}")
            self.assertEqual(pose, before, "a refused command must not move the robot")
            self.assertEqual(len(scan.ranges), 360)
        c.step(0.1, 0.0)  # the node kept running and obeys the next good command
        self.assertGreater(c.truth_pose()[0], before[0])

    def test_out_of_limit_command_is_clamped(self) -> None:
        c = self.client
        x0 = c.truth_pose()[0]
        c.step(50.0, 0.0)
        moved = c.truth_pose()[0] - x0
        self.assertAlmostEqual(moved, 0.22 * 0.2, places=9)

    def _run_node(self, name: str, *params: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            ["rosrun", "tb_stage_sim", "stage_sim_node", f"__name:={name}", *params],
            capture_output=True,
            text=True,
            timeout=60,
            env=dict(os.environ),
        )

    def test_unknown_world_lists_available(self) -> None:
        proc = self._run_node("bad_world", "_world:=no_such_world")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn(
            "unknown world 'no_such_world'; available worlds: arena_4x4, house, maze_physical, turtlebot3_world",
            proc.stderr,
        )

    def test_bad_mode_is_named(self) -> None:
        proc = self._run_node("bad_mode", "_mode:=fast")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("~mode", proc.stderr)

    def test_unknown_parameter_is_named(self) -> None:
        proc = self._run_node("typo", "_wrold:=arena_4x4")
        self.assertEqual(proc.returncode, 2, proc.stderr)
        self.assertIn("unknown field(s) ['~wrold']", proc.stderr)


if __name__ == "__main__":
    rostest.rosrun("tb_stage_sim", "bad_input", TestBadInput)
