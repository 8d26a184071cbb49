#!/usr/bin/env python3
"""A robot clock apart from this computer's: warned about from 0.1 s, and beyond the sensor timeout the arbiter
stops the robot with a reason that names the skew and the fix."""

import threading
import time
import unittest

import rospy
import rostest
from geometry_msgs.msg import Twist
from rosgraph_msgs.msg import Log

from tb_msgs.msg import ArbiterState


class TestClockSkew(unittest.TestCase):
    def test_skew(self) -> None:
        rospy.init_node("test_clock_skew")
        refuses = bool(rospy.get_param("~refuses"))
        cond = threading.Condition()
        states: list[ArbiterState] = []
        logs: list[str] = []

        def on_state(m: ArbiterState) -> None:
            with cond:
                states.append(m)
                cond.notify_all()

        def on_log(m: Log) -> None:
            if m.name == "/dwa_arbiter":
                with cond:
                    logs.append(m.msg)
                    cond.notify_all()

        rospy.Subscriber("/dwa/state", ArbiterState, on_state)
        rospy.Subscriber("/rosout", Log, on_log, queue_size=100)
        cmd = rospy.Publisher("/dql/cmd_vel", Twist, queue_size=1)
        forward = Twist()
        forward.linear.x = 0.05
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:  # a command per 0.2 s (wall) until the arbiter has seen 5+ scans
            cmd.publish(forward)
            time.sleep(0.2)
            with cond:
                if (len(states) >= 25 and any("clock" in m for m in logs)) or (refuses and len(states) >= 25):
                    break
        with cond:
            self.assertGreater(len(states), 15, f"{len(states)} decisions")
            if refuses:
                # Never a command, not even before enough scans to measure a positive skew: a scan that arrives
                # before its stamp proves the skew at once.
                moved = [s.reason for s in states if s.controller != ArbiterState.STOP]
                self.assertEqual(moved, [], f"{len(moved)} of {len(states)} decisions drove")
                reason = states[-1].reason
                self.assertIn("clock skew: this computer's clock is 0.", reason)
                self.assertIn("behind the /scan stamps", reason)
                self.assertIn("chrony", reason)
            else:
                # Stops until the first scan and odometry; from the first command on, a warning and no stop.
                first = next((i for i, s in enumerate(states) if s.controller != ArbiterState.STOP), None)
                self.assertIsNotNone(first, [s.reason for s in states[-3:]])
                stops = [s for s in states[first:] if s.controller == ArbiterState.STOP]
                self.assertEqual(stops, [], [s.reason for s in stops[:3]])
                self.assertTrue(any("behind the /scan stamps" in m and "chrony" in m for m in logs), logs[-5:])


if __name__ == "__main__":
    rostest.rosrun("tb_dwa_assist", "clock_skew", TestClockSkew)
