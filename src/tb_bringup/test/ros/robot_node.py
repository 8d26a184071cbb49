#!/usr/bin/env python3
"""robot.launch on the robot's interface only: episodes run, goals come from the map (or the list) in the map
frame, the arbiter owns /cmd_vel and drives the robot home between episodes."""

import math
import threading
import unittest
from pathlib import Path

import rosgraph
import rospy
import rostest
import tf2_ros
from agent_wait import wait_for_episodes
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from tb_msgs.msg import ArbiterState
from tb_stage_sim.world import load_world


class TestRobotLaunch(unittest.TestCase):
    def test_robot_launch_trains_on_the_bringup_interface(self) -> None:
        rospy.init_node("test_robot_launch")
        out = Path(rospy.get_param("~out"))
        source = rospy.get_param("~goal_source")
        assist = bool(rospy.get_param("~assist"))
        goals: list[PoseStamped] = []
        states: list[ArbiterState] = []
        truth: list[Odometry] = []
        rospy.Subscriber("/goal", PoseStamped, goals.append)
        rospy.Subscriber("/dwa/state", ArbiterState, states.append)
        rospy.Subscriber("/stage_sim/ground_truth", Odometry, truth.append)  # observing only
        counts: list[int] = []
        rospy.Subscriber("/scan", LaserScan, lambda m: counts.append(len(m.ranges)))

        master = rosgraph.Master("/test_robot_launch")
        services = {name for name, _ in master.getSystemState()[2]}
        for name in ("/stage_sim/reset", "/stage_sim/teleport", "/stage_sim/set_goal"):
            self.assertNotIn(name, services, f"{name} exists: the stand-in is not the robot's interface")

        metrics = wait_for_episodes(out, 2, timeout=260.0)
        self.assertEqual([m.episode for m in metrics][-2:], [1, 2], "two episodes did not finish")
        if rospy.get_param("~lidar_model") == "lds02":  # SLAM, the arbiter and the agent all ran on these
            self.assertGreater(len(set(counts)), 10, "the LDS-02's beam count should change from scan to scan")
            self.assertTrue(all(230 <= n <= 260 for n in counts), sorted(set(counts)))
        else:
            self.assertEqual(set(counts), {360})
        self.assertTrue(all(m.steps > 0 for m in metrics))

        publishers = dict(master.getSystemState()[0])
        self.assertEqual(publishers.get("/cmd_vel"), ["/dwa_arbiter"], "the arbiter must be the only /cmd_vel source")
        # The stand-in publishes no base_footprint -> base_link -> base_scan, as turtlebot3_robot.launch: robot.launch
        # does, with the URDF's offsets (SLAM above could not have placed a scan otherwise).
        self.assertEqual(publishers.get("/tf_static"), ["/burger_tf"])
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        scan = buffer.lookup_transform("base_footprint", "base_scan", rospy.Time(0), rospy.Duration(5.0))
        t = scan.transform.translation
        self.assertEqual((round(t.x, 6), round(t.y, 6), round(t.z, 6)), (-0.032, 0.0, 0.182))
        self.assertNotIn("/stage_sim/collision", publishers)

        self.assertGreaterEqual(len(goals), 2)
        self.assertTrue(all(g.header.frame_id == "map" for g in goals))
        world = load_world("maze_physical")
        points = rospy.get_param("~robot/goals")
        for g in goals:
            x, y = g.pose.position.x, g.pose.position.y
            if source == "list":
                self.assertTrue(any(math.dist((x, y), p) < 1e-6 for p in points), f"goal {(x, y)} not in the list")
            else:  # the SLAM map frame is the world frame here (spawn at the origin); SLAM error < 0.1 m
                self.assertGreaterEqual(world.clearance(x, y), 0.3 - 0.15, f"goal {(x, y)} too close to a wall")

        controllers = [s.controller for s in states]
        self.assertIn(ArbiterState.DRIVE_HOME, controllers, "no drive home between episodes")
        if not assist:
            self.assertNotIn(ArbiterState.DWA, controllers, "assist:=false but the DWA took over")
        # Episode 2 starts where drive-home left the robot: near home (0, 0).
        second = [g for g in goals if g.header.stamp > metrics[-2].header.stamp]
        self.assertTrue(second, "no goal published for episode 2")
        stamp = second[0].header.stamp
        at = min(truth, key=lambda o: abs((o.header.stamp - stamp).to_sec()))
        p = at.pose.pose.position
        self.assertLess(math.hypot(p.x, p.y), 0.35, f"episode 2 started at {(p.x, p.y)}, not at home")
        threading.Event().wait(0.1)


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "robot_launch", TestRobotLaunch)
