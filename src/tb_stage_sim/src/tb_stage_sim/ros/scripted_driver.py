"""Drive the robot through waypoints in lockstep with the simulator, then render world, trajectory and last scan."""

from __future__ import annotations

import math
import sys
import threading
from dataclasses import dataclass, field
from typing import Any

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from sensor_msgs.msg import LaserScan

from tb_common.config import constraint, from_dict, positive
from tb_common.se2 import yaw_from_quaternion as yaw_of
from tb_stage_sim.config import LidarConfig, SimNodeConfig
from tb_stage_sim.driver import MAZE_TOUR, TOURS, WaypointFollower
from tb_stage_sim.render import render_world
from tb_stage_sim.world import load_world


def _waypoints(value: Any) -> bool:
    return (
        isinstance(value, list)
        and len(value) > 0
        and all(
            isinstance(p, list | tuple)
            and len(p) == 2
            and all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in p)
            for p in value
        )
    )


@dataclass(frozen=True)
class ScriptedDriverConfig:
    """The driver's private parameters (~name)."""

    # a named tour (tb_stage_sim.driver.TOURS); empty: ~waypoints
    tour: str = field(default="", metadata=constraint(lambda t: t == "" or t in TOURS, f"'' or one of {sorted(TOURS)}"))
    waypoints: list[list[float]] = field(
        default_factory=lambda: [list(p) for p in MAZE_TOUR],
        metadata=constraint(_waypoints, "a non-empty list of [x, y] (finite numbers, world frame)"),
    )
    # ground_truth: the same path whatever the odometry noise (SLAM runs); odom: as a robot without a map would
    steer_on: str = field(
        default="odom", metadata=constraint(lambda s: s in ("odom", "ground_truth"), "'odom' or 'ground_truth'")
    )
    max_steps: int = field(default=2000, metadata=constraint(positive, "a positive integer"))
    out: str = ""  # PNG of world, trajectory and last scan written when the tour ends; empty: none


class ScriptedDriver:
    def __init__(self, config: ScriptedDriverConfig) -> None:
        waypoints = TOURS[config.tour] if config.tour else config.waypoints
        self.follower = WaypointFollower([tuple(p) for p in waypoints])
        self.steer_on = config.steer_on
        self.max_steps = config.max_steps
        self.out = config.out
        self.cond = threading.Condition()
        self.scan: LaserScan | None = None
        self.odom: Odometry | None = None
        self.trajectory: list[tuple[float, float]] = []
        self.truth = (0.0, 0.0, 0.0)
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1)
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=5, tcp_nodelay=True)
        rospy.Subscriber("stage_sim/ground_truth", Odometry, self.on_truth, queue_size=50, tcp_nodelay=True)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=5, tcp_nodelay=True)

    def on_odom(self, msg: Odometry) -> None:
        with self.cond:
            self.odom = msg
            self.cond.notify_all()

    def on_truth(self, msg: Odometry) -> None:
        p = msg.pose.pose
        self.truth = (p.position.x, p.position.y, yaw_of(p.orientation))
        self.trajectory.append(self.truth[:2])

    def on_scan(self, msg: LaserScan) -> None:
        with self.cond:
            self.scan = msg
            self.cond.notify_all()

    def wait_scan_after(self, stamp: rospy.Time, timeout: float = 10.0) -> bool:
        with self.cond:
            return self.cond.wait_for(
                lambda: self.scan is not None and self.odom is not None and self.scan.header.stamp > stamp, timeout
            )

    def run(self) -> int:
        if not self.wait_scan_after(rospy.Time(0), 30.0):
            rospy.logerr("scripted_driver: no /scan within 30 s; is the simulator running?")
            return 1
        while self.cmd_pub.get_num_connections() == 0 and not rospy.is_shutdown():
            threading.Event().wait(0.05)  # wall time: sim time only moves when we command
        steps = 0
        while not self.follower.done and steps < self.max_steps and not rospy.is_shutdown():
            with self.cond:
                p, last = self.odom.pose.pose, self.scan.header.stamp
                x, y, yaw = (p.position.x, p.position.y, yaw_of(p.orientation))
                if self.steer_on == "ground_truth":
                    x, y, yaw = self.truth
            v, w = self.follower.command(x, y, yaw)
            cmd = Twist()
            cmd.linear.x, cmd.angular.z = v, w
            self.cmd_pub.publish(cmd)
            if not self.wait_scan_after(last):
                rospy.logerr("scripted_driver: the simulator stopped answering /cmd_vel")
                return 1
            steps += 1
        rospy.loginfo(
            "scripted_driver: %s after %d steps", "tour complete" if self.follower.done else "step limit", steps
        )
        if self.out:
            sim = from_dict(SimNodeConfig, rospy.get_param("stage_sim", {}), source=rospy.resolve_name("stage_sim"))
            world_name, config = sim.world, sim.sim
            ranges = list(self.scan.ranges)
            lidar: LidarConfig = config.lidar
            path = render_world(
                load_world(world_name),
                self.out,
                trajectory=self.trajectory,
                goals=[self.follower.waypoints[-1]],
                robot=self.truth,
                scan=ranges,
                lidar=lidar,
                title=f"{world_name}: scripted tour, {steps} steps",
            )
            rospy.loginfo("scripted_driver: wrote %s", path)
        return 0 if self.follower.done else 1


def main() -> int:
    rospy.init_node("scripted_driver")
    try:
        driver = ScriptedDriver(
            from_dict(ScriptedDriverConfig, rospy.get_param("~", {}), source=rospy.get_name(), prefix="~")
        )
    except ValueError as exc:
        rospy.logfatal(f"scripted_driver: {exc}")
        return 2
    return driver.run()


if __name__ == "__main__":
    sys.exit(main())
