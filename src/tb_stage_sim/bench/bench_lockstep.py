#!/usr/bin/env python3
"""Lockstep round trips per second through the real ROS graph: a minimal rospy client publishes /cmd_vel and waits
for the /scan it produces. Starts its own master and simulator with roslaunch on a private port."""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import threading
import time

PORT = 11497


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--steps", type=int, default=3000)
    parser.add_argument("--world", default="maze_physical")
    parser.add_argument("--noise", default="stress")
    args = parser.parse_args()
    os.environ["ROS_MASTER_URI"] = f"http://127.0.0.1:{PORT}"
    launch = subprocess.Popen(
        ["roslaunch", "-p", str(PORT), "tb_stage_sim", "sim.launch", f"world:={args.world}", f"noise:={args.noise}"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        import rospy
        from geometry_msgs.msg import Twist
        from sensor_msgs.msg import LaserScan

        rospy.init_node("bench_lockstep", disable_signals=True)
        cond = threading.Condition()
        count = [0]

        def on_scan(_msg: LaserScan) -> None:
            with cond:
                count[0] += 1
                cond.notify()

        rospy.Subscriber("/scan", LaserScan, on_scan, queue_size=10, tcp_nodelay=True)
        pub = rospy.Publisher("/cmd_vel", Twist, queue_size=10)
        deadline = time.monotonic() + 60
        while (count[0] == 0 or pub.get_num_connections() == 0) and time.monotonic() < deadline:
            time.sleep(0.05)
        if count[0] == 0:
            print("bench_lockstep: no /scan from the simulator within 60 s", file=sys.stderr)
            return 1
        cmd = Twist()
        cmd.linear.x, cmd.angular.z = 0.1, 0.5
        latencies = []
        t_start = time.perf_counter()
        for _ in range(args.steps):
            with cond:
                n = count[0]
                t0 = time.perf_counter()
                pub.publish(cmd)
                if not cond.wait_for(lambda n=n: count[0] > n, 10.0):
                    print("bench_lockstep: simulator stopped answering", file=sys.stderr)
                    return 1
                latencies.append(time.perf_counter() - t0)
        elapsed = time.perf_counter() - t_start
        latencies.sort()
        print(f"steps={args.steps} world={args.world} noise={args.noise}")
        print(
            f"lockstep_steps_per_s={args.steps / elapsed:.0f} "
            f"latency_ms_median={latencies[len(latencies) // 2] * 1e3:.2f} "
            f"latency_ms_p99={latencies[int(len(latencies) * 0.99)] * 1e3:.2f}"
        )
        return 0
    finally:
        launch.terminate()
        launch.wait(timeout=30)


if __name__ == "__main__":
    sys.exit(main())
