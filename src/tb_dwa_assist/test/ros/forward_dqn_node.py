#!/usr/bin/env python3
"""A 'DQN' that always drives forward at 0.15 m/s, one command per scan; counts the simulator's collisions."""

import threading
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from sensor_msgs.msg import LaserScan

from tb_msgs.msg import ArbiterState, Collision


class TestForwardDqn(unittest.TestCase):
    def test_walls(self) -> None:
        rospy.init_node("forward_dqn")
        steps = int(rospy.get_param("~steps", 500))
        expect_collisions = bool(rospy.get_param("~expect_collisions"))
        cond = threading.Condition()
        scans: list[LaserScan] = []
        collisions: list[Collision] = []
        states: list[ArbiterState] = []

        def on_scan(msg: LaserScan) -> None:
            with cond:
                scans.append(msg)
                cond.notify_all()

        rospy.Subscriber("/scan", LaserScan, on_scan, tcp_nodelay=True)
        rospy.Subscriber("/stage_sim/collision", Collision, lambda m: m.collided and collisions.append(m))
        rospy.Subscriber("/dwa/state", ArbiterState, states.append)
        pub = rospy.Publisher(rospy.get_param("~cmd_topic"), Twist, queue_size=1, tcp_nodelay=True)
        with cond:
            self.assertTrue(cond.wait_for(lambda: scans, 30.0), "no /scan")
        while pub.get_num_connections() == 0:
            threading.Event().wait(0.05)
        threading.Event().wait(1.0)  # let the arbiter receive the latched map
        cmd = Twist()
        cmd.linear.x = 0.15
        for _ in range(steps):
            with cond:
                n = len(scans)
            pub.publish(cmd)
            with cond:
                self.assertTrue(cond.wait_for(lambda n=n: len(scans) > n, 10.0), "the graph stopped answering")
        threading.Event().wait(0.5)
        if expect_collisions:
            self.assertGreater(len(collisions), 0, "driving straight for 500 steps should hit a wall")
        else:
            self.assertEqual(len(collisions), 0, f"collided {len(collisions)} times behind the arbiter")
            self.assertGreater(states[-1].takeovers, 0, "the arbiter never took over")
            self.assertEqual(len(states), steps, "exactly one /cmd_vel (and state) per DQN command")


if __name__ == "__main__":
    rostest.rosrun("tb_dwa_assist", "forward_dqn", TestForwardDqn)
