#!/usr/bin/env python3
"""kill -9 of the simulator, the arbiter and SLAM in turn during ROS training: no other node dies, no non-zero
/cmd_vel reaches the robot while the node is missing (and it does not move), and training goes on once roslaunch
has respawned it, with every episode in metrics.csv exactly once."""

from __future__ import annotations

import csv
import math
import os
import signal
import threading
import time
import unittest
from pathlib import Path

import rosgraph
import rospy
import rostest
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry

from tb_common.ros.graph import node_pid
from tb_msgs.msg import EpisodeMetrics

NODES = ["/stage_sim", "/world_map_server", "/slam", "/dwa_arbiter", "/dql_agent"]
# the victim, and how long (wall s) after the kill commands already decided may still arrive: SLAM is judged
# missing after the arbiter's wall_timeout (1 s); a dead simulator after one unanswered command (0.5 s)
VICTIMS = [("/dwa_arbiter", 0.3), ("/slam", 1.6), ("/stage_sim", 0.8)]


def wait(condition, seconds: float) -> bool:
    deadline = time.monotonic() + seconds  # wall time: sim time stands still while a node is down
    while time.monotonic() < deadline:
        if condition():
            return True
        threading.Event().wait(0.1)
    return False


class TestFaults(unittest.TestCase):
    def test_kill_9_of_simulator_arbiter_and_slam(self) -> None:
        rospy.init_node("test_faults")
        out = Path(rospy.get_param("~out"))
        lock = threading.Lock()
        metrics: list[EpisodeMetrics] = []
        cmds: list[tuple[float, float, float]] = []  # (wall, v, w)
        truth: list[tuple[float, float, float]] = []  # (wall, x, y)

        def on_cmd(m: Twist) -> None:
            with lock:
                cmds.append((time.monotonic(), m.linear.x, m.angular.z))

        def on_truth(m: Odometry) -> None:
            with lock:
                truth.append((time.monotonic(), m.pose.pose.position.x, m.pose.pose.position.y))

        rospy.Subscriber("/dql/episode_metrics", EpisodeMetrics, metrics.append)
        rospy.Subscriber("/cmd_vel", Twist, on_cmd, queue_size=1000, tcp_nodelay=True)
        rospy.Subscriber("/stage_sim/ground_truth", Odometry, on_truth, queue_size=1000, tcp_nodelay=True)

        def episodes() -> int:
            return max((m.episode for m in metrics), default=0)

        def moving_since(t0: float) -> list[float]:
            with lock:
                return [t for t, v, w in cmds if t > t0 and (v, w) != (0.0, 0.0)]

        self.assertTrue(wait(lambda: episodes() >= 2, 120), "training did not get to episode 2")
        publishers = dict(rosgraph.Master("/test_faults").getSystemState()[0])
        self.assertEqual(publishers.get("/cmd_vel"), ["/dwa_arbiter"], "the arbiter must be the only /cmd_vel source")
        pids = {n: node_pid(n) for n in NODES}
        self.assertNotIn(None, pids.values(), pids)

        for victim, grace in VICTIMS:
            reached = episodes()
            killed = time.monotonic()
            os.kill(pids[victim], signal.SIGKILL)
            back = wait(lambda v=victim: (p := node_pid(v)) is not None and p != pids[v], 60)
            self.assertTrue(back, f"{victim} was not respawned")
            returned = time.monotonic()
            pids[victim] = node_pid(victim)
            # Episodes alone do not show it: one of 100 steps takes about a second of wall time, so two can end (by
            # max_steps, on the stops the robot is held with) before the restarted node lets it drive again.
            self.assertTrue(
                wait(lambda r=reached, t0=killed + grace: episodes() >= r + 2 and moving_since(t0), 150),
                f"training did not go on after {victim} came back",
            )
            # the robot is held until the node is back: the first moving command comes after its restart
            resumed = moving_since(killed + grace)[0]
            with lock:
                after = [(t, v, w) for t, v, w in cmds if t > killed + grace]
                held = [(v, w) for t, v, w in after if t < resumed]
                still = [(x, y) for t, x, y in truth if killed + grace < t < resumed]
            self.assertGreater(resumed, returned, f"the robot moved again before {victim} was back")
            if victim == "/dwa_arbiter":
                gone = [c for t, *c in after if t < returned]
                self.assertEqual(gone, [], "/cmd_vel while its only publisher was down")
            if victim == "/slam":
                self.assertGreater(len(held), 0, "the arbiter sent no stop while SLAM was down")
                self.assertGreater(len(still), 1, "the simulator did not step while SLAM was down")
                x0, y0 = still[0]
                moved = max(math.hypot(x - x0, y - y0) for x, y in still)
                self.assertLess(moved, 0.01, f"the robot moved {moved:.3f} m while SLAM was down")
            rospy.loginfo(
                "faults: %s back after %.1f s, the robot driven again after %.1f s; %d zero commands and %d "
                "simulator steps meanwhile",
                victim,
                returned - killed,
                resumed - killed,
                len(held),
                len(still),
            )
            for name in NODES:
                if name != victim:
                    self.assertEqual(node_pid(name), pids[name], f"{name} died when {victim} was killed")

        rows = []
        with open(out / "metrics.csv") as f:
            rows = [r for r in csv.DictReader(f) if r.get("seed")]  # a row being appended right now may be partial
        numbers = [int(r["episode"]) for r in rows]
        self.assertEqual(numbers, list(range(1, len(numbers) + 1)), "episodes missing or doubled in metrics.csv")
        self.assertGreaterEqual(len(numbers), episodes() - 1)
        for r in rows:
            self.assertTrue(math.isfinite(float(r["episode_return"])), r)
            self.assertEqual(int(r["env_steps"]), sum(int(q["steps"]) for q in rows[: int(r["episode"])]))


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "faults", TestFaults)
