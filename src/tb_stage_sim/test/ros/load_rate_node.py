#!/usr/bin/env python3
"""Realtime mode under several agents' worth of subscribers: scans keep coming at 5 Hz of sim time, and sim time
keeps pace with the wall clock times the real-time factor (a simulator that fell behind would hold the first and
lose the second)."""

import threading
import time
import unittest

import rosgraph
import rospy
import rostest
from sensor_msgs.msg import LaserScan

SUBSCRIBERS = 4


class TestLoadRate(unittest.TestCase):
    def test_scan_rate_held_under_load(self) -> None:
        rospy.init_node("test_load_rate")
        rtf = float(rospy.get_param("~real_time_factor"))
        stamps: list[tuple[float, float]] = []  # (wall, stamp)
        lock = threading.Lock()

        def on_scan(m: LaserScan) -> None:
            with lock:
                stamps.append((time.monotonic(), m.header.stamp.to_sec()))

        rospy.Subscriber("scan", LaserScan, on_scan, queue_size=100, tcp_nodelay=True)
        deadline = time.monotonic() + 40
        while time.monotonic() < deadline:  # every load node connected before measuring
            subs = dict(rosgraph.Master("/test_load_rate").getSystemState()[1]).get("/scan", [])
            if sum(s.startswith("/load_") for s in subs) == SUBSCRIBERS and stamps:
                break
            threading.Event().wait(0.2)
        self.assertEqual(sum(s.startswith("/load_") for s in subs), SUBSCRIBERS, subs)
        threading.Event().wait(2.0)  # past start-up
        with lock:
            stamps.clear()
        threading.Event().wait(8.0)
        with lock:
            got = list(stamps)
        wall = got[-1][0] - got[0][0]
        sim = got[-1][1] - got[0][1]
        rate_wall = (len(got) - 1) / wall
        rospy.loginfo(
            "load test: %d subscribers, %.2f scans per wall s (%.2f expected), real-time factor %.2f of %.2f",
            SUBSCRIBERS,
            rate_wall,
            5.0 * rtf,
            sim / wall,
            rtf,
        )
        self.assertAlmostEqual((len(got) - 1) / sim, 5.0, delta=0.25, msg="scans per sim second")
        self.assertAlmostEqual(sim / wall, rtf, delta=0.1 * rtf, msg="sim time fell behind the wall clock")
        self.assertAlmostEqual(rate_wall, 5.0 * rtf, delta=0.1 * 5.0 * rtf)


if __name__ == "__main__":
    rostest.rosrun("tb_stage_sim", "load_rate", TestLoadRate)
