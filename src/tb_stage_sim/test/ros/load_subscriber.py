#!/usr/bin/env python3
"""One agent's worth of subscriptions to the simulator (scan, odom, tf, clock, ground truth), for load tests: each
message is deserialized and counted, as a node that uses it would."""

import rospy
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import LaserScan
from tf2_msgs.msg import TFMessage

if __name__ == "__main__":
    rospy.init_node("load_subscriber", anonymous=True)
    counts = {"scan": 0}

    def count(name):
        def on(_msg) -> None:
            counts[name] = counts.get(name, 0) + 1

        return on

    for topic, kind in (
        ("scan", LaserScan),
        ("odom", Odometry),
        ("tf", TFMessage),
        ("clock", Clock),
        ("stage_sim/ground_truth", Odometry),
    ):
        rospy.Subscriber(topic, kind, count(topic), queue_size=10, tcp_nodelay=True)
    rospy.spin()
