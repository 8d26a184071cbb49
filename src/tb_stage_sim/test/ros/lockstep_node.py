#!/usr/bin/env python3
"""Lockstep: N commands give exactly N scans at exactly N control periods; fields and frames are the LDS-01's."""

import itertools
import math
import threading
import unittest

import rospy
import rostest
import tf2_ros
from sim_client import SimClient

PERIOD_NS = 200_000_000


class TestLockstep(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_lockstep")
        cls.client = SimClient()
        cls.client.wait_ready()

    def test_1_n_commands_n_scans(self) -> None:
        c = self.client
        with c.cond:
            start = len(c.scans)
            t0 = c.scans[-1].header.stamp.to_nsec()
        n = 150
        for i in range(n):
            c.step(0.15, 1.5 * math.sin(i / 10.0))
        threading.Event().wait(1.0)  # anything extra would arrive within this second
        with c.cond:
            got = c.scans[start:]
            clock = list(c.clock)
        self.assertEqual(len(got), n, "exactly one /scan per /cmd_vel")
        stamps = [s.header.stamp.to_nsec() for s in got]
        self.assertEqual(stamps, [t0 + (i + 1) * PERIOD_NS for i in range(n)])
        self.assertTrue(all(b >= a for a, b in itertools.pairwise(clock)), "/clock went backwards")
        self.assertEqual(clock[-1], stamps[-1])

    def test_2_scan_fields_match_lds01(self) -> None:
        with self.client.cond:
            scan = self.client.scans[-1]
        self.assertEqual(scan.header.frame_id, "base_scan")
        self.assertEqual(len(scan.ranges), 360)
        self.assertEqual(scan.angle_min, 0.0)
        self.assertAlmostEqual(scan.angle_increment, 2 * math.pi / 360, places=6)
        self.assertAlmostEqual(scan.angle_max, 2 * math.pi - 2 * math.pi / 360, places=5)
        self.assertAlmostEqual(scan.range_min, 0.12, places=6)
        self.assertAlmostEqual(scan.range_max, 3.5, places=6)
        self.assertAlmostEqual(scan.scan_time, 0.2, places=6)
        self.assertAlmostEqual(scan.time_increment, 0.2 / 360, places=7)
        # 'stress' noise profile: the real driver's 0.0 for no return; everything else inside the sensor range.
        valid = [r for r in scan.ranges if r != 0.0]
        self.assertGreater(len(valid), 300)
        self.assertTrue(all(0.12 <= r <= 3.5 for r in valid))

    def test_3_frames(self) -> None:
        with self.client.cond:
            odom = self.client.odom
        self.assertEqual(odom.header.frame_id, "odom")
        self.assertEqual(odom.child_frame_id, "base_footprint")
        buf = tf2_ros.Buffer()
        tf2_ros.TransformListener(buf)
        t = self.lookup_while_stepping(buf, "base_footprint", "base_scan")
        self.assertAlmostEqual(t.transform.translation.x, -0.032, places=6)
        self.assertAlmostEqual(t.transform.translation.z, 0.182, places=6)
        for _ in range(3):
            self.client.step(0.1, 0.0)
        position = self.client.odom_position()
        with self.client.cond:
            stamp = self.client.odom.header.stamp
        t = self.lookup_while_stepping(buf, "odom", "base_footprint", stamp)
        self.assertEqual(t.header.stamp, stamp)
        self.assertAlmostEqual(t.transform.translation.x, position.x, places=6)

    def lookup_while_stepping(self, buf, target, source, at=None):
        """Sim time only moves when we command, so wait in wall time (tf arrives on its own connection)."""
        at = rospy.Time(0) if at is None else at
        for _ in range(100):
            if buf.can_transform(target, source, at):
                return buf.lookup_transform(target, source, at)
            threading.Event().wait(0.05)
        self.fail(f"no tf {target} -> {source}")


if __name__ == "__main__":
    rostest.rosrun("tb_stage_sim", "lockstep", TestLockstep)
