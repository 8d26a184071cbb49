"""ROS interface of the 2D simulator: converts messages, parameters and time; physics lives in tb_stage_sim."""

from __future__ import annotations

import math
import sys
import threading
import time

import numpy as np
import rospy
from geometry_msgs.msg import PointStamped, Quaternion, TransformStamped, Twist
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from rospy.numpy_msg import numpy_msg
from sensor_msgs.msg import BatteryState, LaserScan
from std_srvs.srv import Empty, EmptyResponse
from tf2_msgs.msg import TFMessage

from tb_common.config import ConfigError, from_dict
from tb_common.se2 import quaternion_from_yaw
from tb_msgs.msg import Collision
from tb_msgs.srv import SetGoal, SetGoalResponse, Teleport, TeleportResponse
from tb_stage_sim.battery import voltage_at
from tb_stage_sim.config import SimNodeConfig
from tb_stage_sim.errors import WorldError
from tb_stage_sim.simulator import Pose2D, Simulator
from tb_stage_sim.world import load_world


def stamp(time_ns: int) -> rospy.Time:
    return rospy.Time(time_ns // 1_000_000_000, time_ns % 1_000_000_000)


def yaw_quaternion(yaw: float) -> Quaternion:
    return Quaternion(*quaternion_from_yaw(yaw))


class StageSimNode:
    def __init__(self, node_config: SimNodeConfig) -> None:
        self.mode = node_config.mode
        config = node_config.sim
        world = load_world(node_config.world, config.robot_radius)
        seed = node_config.seed
        self.rtf = node_config.real_time_factor
        self.clock_rate = node_config.clock_rate
        self.cmd_timeout_ns = round(node_config.cmd_vel_timeout * 1e9)
        self.stamp_offset_ns = round(node_config.stamp_offset * 1e9)
        self.frames = {
            "world": node_config.world_frame,
            "odom": node_config.odom_frame,
            "base": node_config.base_frame,
            "base_link": node_config.base_link_frame,
            "scan": node_config.scan_frame,
        }
        # Sim time starts one period after zero: ROS reads time 0 as "no time yet".
        self.sim = Simulator(world, config, seed=seed, start_time_ns=round(config.control_period * 1e9))
        self.lock = threading.Lock()
        self.wheel_limit_seen = False
        self.cmd = (0.0, 0.0)
        self.cmd_time_ns = self.sim.time_ns

        latch = self.mode == "lockstep"  # a client that connects late still gets the current observation
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.scan_pub = rospy.Publisher("scan", numpy_msg(LaserScan), queue_size=5, latch=latch)
        self.odom_pub = rospy.Publisher("odom", Odometry, queue_size=5, latch=latch)
        self.tf_pub = rospy.Publisher("/tf", TFMessage, queue_size=20)
        self.truth_pub = rospy.Publisher("~ground_truth", Odometry, queue_size=5, latch=latch)
        # services:=false leaves exactly a robot's bringup interface, so robot launch files are tested against it.
        self.services = node_config.services
        self.collision_pub = None
        if self.services:
            self.collision_pub = rospy.Publisher("~collision", Collision, queue_size=10, tcp_nodelay=True)
            self.goal_pub = rospy.Publisher("~goal", PointStamped, queue_size=1, latch=True)
            rospy.Service("~reset", Empty, self.on_reset)
            rospy.Service("~teleport", Teleport, self.on_teleport)
            rospy.Service("~set_goal", SetGoal, self.on_set_goal)
        self.battery = node_config.battery
        self.battery_pub = rospy.Publisher("battery_state", BatteryState, queue_size=5) if self.battery else None
        self.scan_msg = self._scan_template()
        if node_config.static_tf:
            self.tf_static_pub = rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True)
            self.publish_static_tf()
        with self.lock:
            self.publish_observation()
        rospy.Subscriber(
            "cmd_vel", Twist, self.on_cmd_vel, queue_size=100 if self.mode == "lockstep" else 1, tcp_nodelay=True
        )
        rospy.loginfo(
            "stage_sim: world '%s' (%s), mode %s, seed %d, control period %.3f s%s",
            world.name,
            world.source,
            self.mode,
            seed,
            config.control_period,
            "" if self.services else ", bringup interface only (no services, no contact topic)",
        )

    # --- inputs ------------------------------------------------------------------------------------------------
    def on_cmd_vel(self, msg: Twist) -> None:
        with self.lock:
            if self.mode == "lockstep":
                self.step(msg.linear.x, msg.angular.z)
            else:
                self.cmd = (msg.linear.x, msg.angular.z)
                self.cmd_time_ns = self.sim.time_ns

    def step(self, v: float, w: float) -> None:
        result = self.sim.step(v, w)
        if result.command_problem:
            rospy.logwarn_throttle(2.0, f"stage_sim: /cmd_vel: {result.command_problem}")
        if result.driven is not None and not self.wheel_limit_seen:
            self.wheel_limit_seen = True  # what the robot does, not a mistake: said once
            cfg = self.sim.config
            rospy.loginfo(
                f"stage_sim: wheel limits on (each wheel <= {cfg.max_wheel_speed:.4f} m/s, as the OpenCR firmware): "
                f"({v:.3f}, {w:.3f}) drives as ({result.driven[0]:.3f}, {result.driven[1]:.3f})"
            )
        if self.collision_pub is None:
            self.publish_observation()
            return
        pose = self.sim.pose
        msg = Collision()
        msg.header.stamp = stamp(result.time_ns)
        msg.header.frame_id = self.frames["world"]
        msg.collided = result.collided
        if result.collided:
            msg.contact.x, msg.contact.y = result.contact
        msg.robot.x, msg.robot.y, msg.robot.theta = pose.x, pose.y, pose.yaw
        self.collision_pub.publish(msg)
        self.publish_observation()

    def on_reset(self, _req: Empty) -> EmptyResponse:
        with self.lock:
            self.sim.reset()
            self.cmd = (0.0, 0.0)
            self.after_jump()
        return EmptyResponse()

    def on_teleport(self, req: Teleport) -> TeleportResponse:
        with self.lock:
            try:
                self.sim.teleport(Pose2D(req.pose.x, req.pose.y, req.pose.theta))
            except WorldError as exc:
                return TeleportResponse(False, str(exc))
            self.cmd = (0.0, 0.0)
            self.after_jump()
        return TeleportResponse(True, "")

    def on_set_goal(self, req: SetGoal) -> SetGoalResponse:
        x, y = req.goal.x, req.goal.y
        if not (math.isfinite(x) and math.isfinite(y)):
            return SetGoalResponse(False, f"set_goal: goal must be finite, got ({x}, {y})")
        with self.lock:
            self.sim.goal = (x, y)
            msg = PointStamped()
            msg.header.stamp = stamp(self.sim.time_ns)
            msg.header.frame_id = self.frames["world"]
            msg.point.x, msg.point.y = x, y
            self.goal_pub.publish(msg)
        return SetGoalResponse(True, "")

    def after_jump(self) -> None:
        """In lockstep the client waits for a fresh observation; time moves on one period (never backwards)."""
        if self.mode == "lockstep":
            self.sim.time_ns += self.sim.period_ns
            self.publish_observation()

    # --- outputs -----------------------------------------------------------------------------------------------
    def _scan_template(self) -> LaserScan:
        lidar = self.sim.config.lidar
        msg = numpy_msg(LaserScan)()
        msg.header.frame_id = self.frames["scan"]
        msg.angle_min = lidar.angle_min
        msg.angle_increment = lidar.angle_increment
        msg.angle_max = lidar.angle_min + lidar.angle_increment * (lidar.beams - 1)
        msg.time_increment = lidar.scan_time / lidar.beams
        msg.scan_time = lidar.scan_time
        msg.range_min = lidar.range_min
        msg.range_max = lidar.range_max
        msg.intensities = np.zeros(0, dtype=np.float32)  # the sim models no reflectance
        return msg

    def publish_static_tf(self) -> None:
        lidar = self.sim.config.lidar
        base_link = TransformStamped()
        base_link.header.frame_id = self.frames["base"]
        base_link.child_frame_id = self.frames["base_link"]
        base_link.transform.translation.z = lidar.base_link_z
        base_link.transform.rotation.w = 1.0
        scan = TransformStamped()
        scan.header.frame_id = self.frames["base_link"]
        scan.child_frame_id = self.frames["scan"]
        scan.transform.translation.x = lidar.mount_x
        scan.transform.translation.y = lidar.mount_y
        scan.transform.translation.z = lidar.mount_z - lidar.base_link_z
        scan.transform.rotation.w = 1.0
        for t in (base_link, scan):
            t.header.stamp = stamp(self.sim.time_ns)
        self.tf_static_pub.publish(TFMessage([base_link, scan]))

    def publish_clock(self, time_ns: int) -> None:
        self.clock_pub.publish(Clock(clock=stamp(time_ns)))

    def publish_observation(self) -> None:
        """Clock first so subscribers' time is current, scan last: the scan is the 'step done' signal."""
        now = stamp(self.sim.time_ns + self.stamp_offset_ns)
        self.publish_clock(self.sim.time_ns)
        odom_pose, truth = self.sim.odom_pose, self.sim.pose
        v, w = self.sim.velocity

        tf = TransformStamped()
        tf.header.stamp = now
        tf.header.frame_id = self.frames["odom"]
        tf.child_frame_id = self.frames["base"]
        tf.transform.translation.x, tf.transform.translation.y = odom_pose.x, odom_pose.y
        tf.transform.rotation = yaw_quaternion(odom_pose.yaw)
        self.tf_pub.publish(TFMessage([tf]))

        for pub, pose, frame in ((self.odom_pub, odom_pose, "odom"), (self.truth_pub, truth, "world")):
            msg = Odometry()
            msg.header.stamp = now
            msg.header.frame_id = self.frames[frame]
            msg.child_frame_id = self.frames["base"]
            msg.pose.pose.position.x, msg.pose.pose.position.y = pose.x, pose.y
            msg.pose.pose.orientation = yaw_quaternion(pose.yaw)
            msg.twist.twist.linear.x, msg.twist.twist.angular.z = v, w
            pub.publish(msg)

        if self.battery_pub is not None:
            battery = BatteryState()
            battery.header.stamp = now
            battery.voltage = voltage_at(self.battery, self.sim.time_ns * 1e-9)
            battery.present = True
            battery.power_supply_technology = BatteryState.POWER_SUPPLY_TECHNOLOGY_LIPO
            battery.design_capacity = 1.8  # Ah: the Burger's 11.1 V LiPo
            battery.percentage = battery.current = battery.charge = battery.capacity = math.nan
            self.battery_pub.publish(battery)

        self.scan_msg.header.stamp = now
        self.scan_msg.ranges = self.sim.scan()
        lidar = self.sim.config.lidar
        if lidar.beams_spread:  # an LDS-02: the layout of this scan's count
            n = len(self.scan_msg.ranges)
            self.scan_msg.angle_increment = 2.0 * math.pi / n
            self.scan_msg.angle_max = lidar.angle_min + self.scan_msg.angle_increment * (n - 1)
            self.scan_msg.time_increment = lidar.scan_time / n
        self.scan_pub.publish(self.scan_msg)

    # --- realtime loop -----------------------------------------------------------------------------------------
    def run_realtime(self) -> None:
        """Advance sim time on the wall clock (times the real-time factor); step physics once per period."""
        tick_ns = max(1, round(1e9 / self.clock_rate))
        wall0, sim0 = time.monotonic(), self.sim.time_ns
        clock_ns = sim0
        while not rospy.is_shutdown():
            clock_ns += tick_ns
            delay = wall0 + (clock_ns - sim0) * 1e-9 / self.rtf - time.monotonic()
            if delay > 0:
                time.sleep(delay)
            with self.lock:
                if clock_ns < self.sim.time_ns:  # a reset or teleport moved time on
                    clock_ns = self.sim.time_ns
                if clock_ns >= self.sim.time_ns + self.sim.period_ns:
                    v, w = self.cmd
                    if self.sim.time_ns - self.cmd_time_ns >= self.cmd_timeout_ns:
                        v = w = 0.0  # like the OpenCR firmware's motor timeout
                    self.step(v, w)
                    clock_ns = self.sim.time_ns
                else:
                    self.publish_clock(clock_ns)


def main() -> int:
    rospy.init_node("stage_sim")
    try:
        node = StageSimNode(from_dict(SimNodeConfig, rospy.get_param("~", {}), source=rospy.get_name(), prefix="~"))
    except (WorldError, ConfigError) as exc:
        rospy.logfatal(f"stage_sim: {exc}")
        print(f"stage_sim: {exc}", file=sys.stderr)
        return 2
    if node.mode == "realtime":
        node.run_realtime()
    else:
        rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
