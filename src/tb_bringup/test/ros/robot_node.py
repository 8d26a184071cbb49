#!/usr/bin/env python3
"""robot.launch on the robot's interface only: episodes run, goals come from the map (or the list) in the map
frame, the arbiter owns /cmd_vel and drives the robot home between episodes. What a robot adds on top: its clock
0.2 s apart from this computer's (warned), each wheel held to the firmware's limit, the battery running low once
(training pauses and resumes), the e-stop pressed once and a teleop nudge (held: nothing learned from them)."""

import math
import threading
import time
import unittest
from pathlib import Path

import rosgraph
import rospy
import rostest
import tf2_ros
from agent_wait import wait_for_episodes
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Log
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Bool

from tb_msgs.msg import AgentStep, ArbiterState
from tb_stage_sim.world import load_world


class Person:
    """Once training has resumed after the battery pause and an episode is a few steps in: the e-stop for 3 s, then
    a teleop nudge forward for 1.5 s (wall)."""

    def __init__(self, truth: list[Odometry], steps: list[tuple[float, AgentStep]], logs: list[Log]) -> None:
        self.truth, self.steps, self.logs = truth, steps, logs
        self.estop = rospy.Publisher("/e_stop", Bool, queue_size=1, latch=True)
        self.teleop = rospy.Publisher("/teleop/cmd_vel", Twist, queue_size=1)
        self.pressed = self.released = self.teleop_end = math.nan  # wall times
        self.still: tuple[Odometry, Odometry] | None = None
        self.thread = threading.Thread(target=self.run, daemon=True)
        self.thread.start()

    def resumed(self) -> bool:
        return any(m.name == "/dql_agent" and "training resumes" in m.msg for m in list(self.logs))

    def run(self) -> None:
        while not rospy.is_shutdown():
            fresh = [s for t, s in list(self.steps) if t > time.monotonic() - 0.3]
            if self.resumed() and fresh and fresh[-1].step <= 10:
                break
            time.sleep(0.05)
        self.pressed = time.monotonic()
        self.estop.publish(Bool(True))
        time.sleep(0.5)  # the command in flight when it was pressed
        before = self.truth[-1]
        time.sleep(2.5)
        self.still = (before, self.truth[-1])
        self.released = time.monotonic()
        self.estop.publish(Bool(False))
        nudge = Twist()
        nudge.linear.x = 0.05
        for _ in range(15):
            self.teleop.publish(nudge)
            time.sleep(0.1)
        self.teleop_end = time.monotonic()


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
        steps: list[tuple[float, AgentStep]] = []
        rospy.Subscriber("/dql/step", AgentStep, lambda m: steps.append((time.monotonic(), m)), queue_size=100)
        logs: list[Log] = []
        rospy.Subscriber("/rosout", Log, logs.append, queue_size=500)
        diagnostics: list[DiagnosticStatus] = []
        rospy.Subscriber("/diagnostics", DiagnosticArray, lambda m: diagnostics.extend(m.status))
        person = Person(truth, steps, logs)

        master = rosgraph.Master("/test_robot_launch")
        services = {name for name, _ in master.getSystemState()[2]}
        for name in ("/stage_sim/reset", "/stage_sim/teleport", "/stage_sim/set_goal"):
            self.assertNotIn(name, services, f"{name} exists: the stand-in is not the robot's interface")

        metrics = wait_for_episodes(out, 3, timeout=260.0)
        self.assertEqual([m.episode for m in metrics][-3:], [1, 2, 3], "three episodes did not finish")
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
        self.check_what_a_robot_adds(person, metrics, states, steps, logs)
        held = [d for d in diagnostics if d.name == "dwa_arbiter: control" and d.level == DiagnosticStatus.WARN]
        self.assertTrue(any("e-stop" in d.message for d in held), {d.message for d in diagnostics})
        threading.Event().wait(0.1)

    def check_what_a_robot_adds(self, person, metrics, states, steps, logs) -> None:
        said = [(m.name, m.msg) for m in logs]
        self.assertTrue(any(n == "/dwa_arbiter" and "behind the /scan stamps" in t for n, t in said), "no skew warning")
        self.assertTrue(any(n == "/stage_sim" and "wheel limits on" in t for n, t in said), "wheels not limited")
        agent = [t for n, t in said if n == "/dql_agent"]
        paused = [i for i, t in enumerate(agent) if "battery" in t and "pausing until 11.6 V" in t]
        self.assertEqual(len(paused), 1, agent[-5:])
        self.assertTrue(any("training resumes" in t for t in agent[paused[0] :]), agent[-5:])
        # The e-stop held the robot still, the agent took no step meanwhile, and the held steps are not counted.
        person.thread.join(timeout=10.0)
        self.assertFalse(math.isnan(person.teleop_end), "the e-stop was never pressed")
        before, after = person.still
        moved = math.dist(
            (before.pose.pose.position.x, before.pose.pose.position.y),
            (after.pose.pose.position.x, after.pose.pose.position.y),
        )
        self.assertLess(moved, 0.005, "the robot moved while the e-stop was pressed")
        during = [s for t, s in steps if person.pressed + 0.5 < t < person.released]
        self.assertEqual(during, [], "the agent stepped while held")
        reasons = [s.reason for s in states if s.controller == ArbiterState.HELD]
        self.assertTrue(any("e-stop" in r for r in reasons), set(reasons))
        self.assertTrue(any("teleop drives" in r for r in reasons), set(reasons))
        # The e-stop and the nudge after it hold one step or two: the DQN's command waits through both.
        self.assertGreaterEqual(sum(m.held_steps for m in metrics), 1, [m.held_steps for m in metrics])
        self.assertEqual(metrics[-1].env_steps, sum(m.steps for m in metrics))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "robot_launch", TestRobotLaunch)
