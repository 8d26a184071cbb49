"""The training loop's robot, seen through ROS topics: one action per scan, resetting by a pluggable strategy.

This module imports rospy and is used by nodes only; the core modules never import it.
"""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty

from tb_common.ros.clock import stamp_order
from tb_common.ros.tf import TF_ERRORS, corrected_pose, lookup_wall, odometry_pose
from tb_common.stamps import Order
from tb_dql_agent.actions import command
from tb_dql_agent.env import EpisodeInterruptedError, StepResult
from tb_dql_agent.observation import ObservationError
from tb_msgs.msg import ArbiterState, Collision
from tb_msgs.srv import SetGoal

Pose = tuple[float, float, float]


class RosEnv:
    def __init__(
        self,
        beams: int,
        reset: str = "service",
        reset_service: str = "/stage_sim/reset",
        collision_topic: str = "/stage_sim/collision",
        set_goal_service: str = "/stage_sim/set_goal",
        goal_frame: str = "odom",
        pose_frame: str = "",
        base_frame: str = "base_footprint",
        arbiter_state_topic: str = "",
        drive_home_action: str = "drive_home",
        home: tuple[float, float] = (0.0, 0.0),
        step_timeout: float = 10.0,
        stop_timeout: float = 30.0,
    ):
        self.beams, self.step_timeout, self.goal_frame = beams, step_timeout, goal_frame
        self.stop_timeout = stop_timeout  # wall s the arbiter may hold the robot stopped before the episode is given up
        self.time_jumped = False
        self.beam_angles = 2.0 * math.pi / beams * np.arange(beams)
        self.cond = threading.Condition()
        self.scan: LaserScan | None = None
        self.odom: list[Odometry] = []
        self.contacts: dict[int, bool] = {}
        self.cmd_pub = rospy.Publisher("cmd_vel", Twist, queue_size=1, tcp_nodelay=True)
        self.goal_pub = rospy.Publisher("goal", PoseStamped, queue_size=1, latch=True)
        rospy.Subscriber("scan", LaserScan, self._on_scan, queue_size=5, tcp_nodelay=True)
        rospy.Subscriber("odom", Odometry, self._on_odom, queue_size=50, tcp_nodelay=True)
        self.use_contacts = bool(collision_topic)
        if self.use_contacts:
            rospy.Subscriber(collision_topic, Collision, self._on_contact, queue_size=50, tcp_nodelay=True)
        if reset not in ("service", "drive", "none"):
            raise ValueError(f"~reset: expected 'service', 'drive' or 'none', got {reset!r}")
        self.reset_mode = reset
        # drive: the arbiter's drive-home action; the reset service (if any) stays the fallback when it fails.
        self.reset_proxy = rospy.ServiceProxy(reset_service, Empty) if reset_service and reset != "none" else None
        self.home = home
        self.drive_client = None
        if reset == "drive":
            import actionlib

            from tb_msgs.msg import DriveHomeAction

            self.drive_client = actionlib.SimpleActionClient(drive_home_action, DriveHomeAction)
        self.drive_failures = 0
        self.drive_resets = 0
        self.arbiter_states: dict[int, ArbiterState] = {}
        self.use_arbiter = bool(arbiter_state_topic)
        if self.use_arbiter:
            rospy.Subscriber(arbiter_state_topic, ArbiterState, self._on_arbiter, queue_size=50, tcp_nodelay=True)
        self.reset_service = reset_service
        self.set_goal_proxy = rospy.ServiceProxy(set_goal_service, SetGoal) if set_goal_service else None
        self._last_stamp = rospy.Time(0)
        # Pose from /odom (simulation), or /odom corrected by tf pose_frame -> odom (e.g. "map" when SLAM runs).
        self.pose_frame, self.base_frame = pose_frame, base_frame
        if pose_frame:
            self.tf_buffer = tf2_ros.Buffer()
            self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)

    # --- callbacks ---------------------------------------------------------------------------------------------
    def _on_scan(self, msg: LaserScan) -> None:
        if len(msg.ranges) != self.beams:
            rospy.logerr_throttle(5.0, f"/scan: expected {self.beams} ranges, got {len(msg.ranges)}; message dropped")
            return
        now = rospy.Time.now()
        with self.cond:
            arrival = stamp_order(msg.header.stamp, None if self.scan is None else self.scan.header.stamp, now)
            if arrival is Order.AHEAD:
                # buffered on the connection of a simulator that died, dated on its clock
                rospy.logwarn_throttle(5.0, f"/scan at {msg.header.stamp.to_sec():.3f} is ahead of the clock; dropped")
                return
            if arrival is Order.LATE:
                rospy.logwarn_throttle(5.0, f"/scan at {msg.header.stamp.to_sec():.3f} out of order; dropped")
                return
            if arrival is Order.CLOCK_BACK:
                rospy.logwarn(
                    f"/scan went back in time by {(self.scan.header.stamp - msg.header.stamp).to_sec():.3f} s "
                    "(simulator restarted?): the episode is played again"
                )
                self.time_jumped = True
                # what is dated after this scan came from the old clock
                t = msg.header.stamp
                self.odom = [o for o in self.odom if o.header.stamp <= t]
                self.contacts = {k: v for k, v in self.contacts.items() if k <= t.to_nsec()}
                self.arbiter_states = {k: v for k, v in self.arbiter_states.items() if k <= t.to_nsec()}
            self.scan = msg
            self.cond.notify_all()

    def _on_odom(self, msg: Odometry) -> None:
        p = msg.pose.pose
        if not all(math.isfinite(v) for v in (p.position.x, p.position.y, p.orientation.z, p.orientation.w)):
            rospy.logwarn_throttle(5.0, "/odom: non-finite pose; message dropped")
            return
        with self.cond:
            self.odom = [*self.odom[-20:], msg]
            self.cond.notify_all()

    def _on_contact(self, msg: Collision) -> None:
        with self.cond:
            self.contacts[msg.header.stamp.to_nsec()] = msg.collided
            if len(self.contacts) > 100:
                self.contacts.pop(next(iter(self.contacts)))
            self.cond.notify_all()

    def _on_arbiter(self, msg: ArbiterState) -> None:
        with self.cond:
            self.arbiter_states[msg.header.stamp.to_nsec()] = msg
            if len(self.arbiter_states) > 100:
                self.arbiter_states.pop(next(iter(self.arbiter_states)))
            self.cond.notify_all()

    # --- the Env interface -------------------------------------------------------------------------------------
    def wait_ready(self, timeout: float = 60.0) -> None:
        with self.cond:
            if not self.cond.wait_for(lambda: self.scan is not None and self.odom, timeout):
                raise RuntimeError(f"no /scan and /odom within {timeout:.0f} s: is the robot or simulator running?")
        for _ in range(int(timeout / 0.05)):
            if self.cmd_pub.get_num_connections() > 0:
                break
            threading.Event().wait(0.05)
        child = self.odom[-1].child_frame_id
        if child and child != self.base_frame:
            rospy.logwarn(f"/odom: child_frame_id is '{child}', expected ~base_frame '{self.base_frame}'")
        if self.drive_client is not None and not self.drive_client.wait_for_server(rospy.Duration(timeout)):
            raise RuntimeError("~reset is 'drive' but no drive_home action server answered (is dwa_arbiter running?)")
        elif self.reset_proxy is not None and self.drive_client is None:
            self.reset_proxy.wait_for_service(timeout)

    def _observation_after(self, stamp: rospy.Time, after_step: bool = True) -> tuple[np.ndarray, Pose, bool]:
        """The first scan newer than `stamp`, with the odometry (and, after a step, contact state) of that instant."""

        def scan_ready() -> bool:
            return self.time_jumped or (self.scan is not None and self.scan.header.stamp > stamp)

        with self.cond:
            if not self.cond.wait_for(scan_ready, self.step_timeout):
                raise EpisodeInterruptedError(
                    f"no new /scan within {self.step_timeout} s (wall): is the simulator (or the arbiter) running?"
                )
            if self.time_jumped:
                self.time_jumped = False
                self._last_stamp = rospy.Time(0)
                raise EpisodeInterruptedError("/scan went back in time")
            scan = self.scan
            t = scan.header.stamp

            def paired() -> bool:
                odom_ok = any(o.header.stamp >= t for o in self.odom)
                return odom_ok and (not (self.use_contacts and after_step) or t.to_nsec() in self.contacts)

            # In lockstep odom and contact carry the scan's stamp; on a robot odom runs faster than the scan.
            if not self.cond.wait_for(paired, 1.0):
                rospy.logwarn_throttle(
                    10.0, f"scan at {t.to_sec():.2f}: no odometry/contact of that time within 1 s; using the latest"
                )
            if not self.odom:
                raise EpisodeInterruptedError(f"no /odom for the scan at {t.to_sec():.2f}")
            odom = next((o for o in self.odom if o.header.stamp >= t), self.odom[-1])
            collided = self.contacts.get(t.to_nsec(), False)
        self._last_stamp = t
        ranges = np.asarray(scan.ranges, dtype=np.float32)
        if ranges.shape != (self.beams,):
            raise ObservationError(f"/scan: expected {self.beams} ranges, got {ranges.shape}")
        if self.pose_frame:
            return ranges, self._tf_pose(odom), collided
        return ranges, odometry_pose(odom), collided

    def _tf_pose(self, odom: Odometry) -> Pose:
        """The robot in pose_frame: the odometry pose of the scan's instant composed with the latest pose_frame ->
        odom. SLAM's correction changes only at its updates (GMapping holds it between them), so waiting for one
        dated after the scan would add latency and change nothing."""
        frame = odom.header.frame_id or "odom"
        # Wall time, and only until the first correction arrives: in lockstep nothing moves while we wait.
        try:
            t = lookup_wall(self.tf_buffer, self.pose_frame, frame, rospy.Time(0), timeout=2.0, poll=0.05)
        except TF_ERRORS as exc:
            raise EpisodeInterruptedError(f"tf {self.pose_frame} -> {frame} (is SLAM running?): {exc}") from None
        return corrected_pose(t.transform, odom)

    def _latest_stamp(self) -> rospy.Time:
        with self.cond:
            return max(self._last_stamp, self.scan.header.stamp)

    def _settle(self) -> rospy.Time:
        """The stamp of the last scan once scans stop arriving for 50 ms (drive-home's last ones are in flight)."""
        for _ in range(20):
            with self.cond:
                n = self.scan.header.stamp
            threading.Event().wait(0.05)
            with self.cond:
                if self.scan.header.stamp == n:
                    break
        return self._latest_stamp()

    def reset(self) -> tuple[np.ndarray, Pose]:
        # The observation returned must come after the reset, not be the latched or in-flight one from before.
        if self.drive_client is not None:
            driven = self._drive_home()
            stamp = self._settle()
            if driven or self.reset_proxy is None:
                self.publish_cmd(0.0, 0.0)  # one still step: the observation the next episode starts from
            else:
                self._call_reset()
        elif self.reset_proxy is not None:
            stamp = self._latest_stamp()
            self._call_reset()
        else:
            stamp = self._latest_stamp()
            self.publish_cmd(0.0, 0.0)
        ranges, pose, _ = self._observation_after(stamp, after_step=False)
        return ranges, pose

    def _call_reset(self) -> None:
        try:
            self.reset_proxy()
        except (rospy.ServiceException, rospy.ROSException) as exc:  # the simulator restarting
            raise EpisodeInterruptedError(f"{self.reset_service}: {exc}") from None

    def _drive_server_up(self) -> bool:
        """actionlib's wait_for_server counts in ROS time, which stands still in lockstep while nothing steps."""
        client = self.drive_client.action_client
        return client.pub_goal.get_num_connections() > 0 and client.result_sub.get_num_connections() > 0

    def _drive_home(self) -> bool:
        import actionlib
        from geometry_msgs.msg import Pose2D

        from tb_msgs.msg import DriveHomeGoal

        up_by = time.monotonic() + 5.0
        while not self._drive_server_up() and time.monotonic() < up_by and not rospy.is_shutdown():
            threading.Event().wait(0.05)
        if not self._drive_server_up():
            self.drive_resets += 1
            self.drive_failures += 1
            rospy.logwarn("drive home: no drive_home action server (is dwa_arbiter running?)")
            return False
        self.drive_client.send_goal(DriveHomeGoal(target=Pose2D(self.home[0], self.home[1], 0.0)))
        deadline = time.monotonic() + 600.0  # wall time: the action bounds itself in sim time
        done = (
            actionlib.GoalStatus.SUCCEEDED,
            actionlib.GoalStatus.ABORTED,
            actionlib.GoalStatus.PREEMPTED,
            actionlib.GoalStatus.REJECTED,
            actionlib.GoalStatus.RECALLED,
        )
        while self.drive_client.get_state() not in done and time.monotonic() < deadline and not rospy.is_shutdown():
            if not self._drive_server_up():  # the arbiter died with the goal: no result will come
                break
            threading.Event().wait(0.01)
        if self.drive_client.get_state() not in done:
            self.drive_client.cancel_goal()  # or the arbiter keeps ignoring the DQN
            threading.Event().wait(0.5)
        result = self.drive_client.get_result()
        for _ in range(20):  # the status can report the end before the result message has arrived
            if result is not None:
                break
            threading.Event().wait(0.05)
            result = self.drive_client.get_result()
        self.drive_resets += 1
        if result is not None and result.success:
            return True
        self.drive_failures += 1
        outcome = result.outcome if result is not None else "no result"
        rospy.logwarn(f"drive home failed ({outcome}); " + ("teleporting" if self.reset_proxy else "starting here"))
        return False

    def publish_cmd(self, v: float, w: float) -> None:
        msg = Twist()
        msg.linear.x, msg.angular.z = v, w
        self.cmd_pub.publish(msg)

    def step(self, action: int) -> StepResult:
        stamp = self._last_stamp
        self.publish_cmd(*command(action))
        ranges, pose, collided = self._observation_after(stamp)
        if not self.use_arbiter:
            return StepResult(ranges, pose, collided)
        state = self._decision(stamp)
        # The arbiter holds the robot while a sensor or SLAM is missing: wait (asking again, which in lockstep is
        # what steps the simulator) instead of playing the episode on with a robot that does not move.
        give_up = time.monotonic() + self.stop_timeout
        while state is not None and state.controller == "stop" and not collided:
            rospy.logwarn_throttle(5.0, f"the arbiter holds the robot ({state.reason}); waiting")
            if time.monotonic() > give_up:
                raise EpisodeInterruptedError(f"the arbiter held the robot for {self.stop_timeout} s: {state.reason}")
            threading.Event().wait(0.1)
            stamp = self._last_stamp
            self.publish_cmd(*command(action))
            ranges, pose, collided = self._observation_after(stamp)
            state = self._decision(stamp)
        if state is None:
            rospy.logwarn_throttle(10.0, f"no arbiter decision stamped {stamp.to_sec():.2f}; counting a DQN step")
            return StepResult(ranges, pose, collided)
        if state.controller == "dqn":
            return StepResult(ranges, pose, collided)
        if state.controller == "stop":  # nothing was driven: nothing to learn as an action
            return StepResult(ranges, pose, collided, True, None)
        return StepResult(ranges, pose, collided, True, (state.cmd.linear.x, state.cmd.angular.z))

    def _decision(self, stamp: rospy.Time) -> ArbiterState | None:
        with self.cond:  # the arbiter stamps its decision with the time of the scan the command answered
            key = stamp.to_nsec()
            self.cond.wait_for(lambda: key in self.arbiter_states, 1.0)
            return self.arbiter_states.get(key)

    def set_goal(self, goal: tuple[float, float]) -> None:
        msg = PoseStamped()
        msg.header.stamp = self._last_stamp
        msg.header.frame_id = self.goal_frame
        msg.pose.position.x, msg.pose.position.y = goal
        msg.pose.orientation.w = 1.0
        self.goal_pub.publish(msg)
        if self.set_goal_proxy is not None:
            try:
                self.set_goal_proxy(Point(goal[0], goal[1], 0.0))
            except rospy.ServiceException as exc:
                rospy.logwarn_throttle(30.0, f"set_goal service: {exc}")

    def state_dict(self) -> dict:
        return {}

    def load_state_dict(self, state: dict) -> None:
        pass


class MapGoals:
    """Goals on the latest map from `topic` (a saved map, or the growing SLAM map): each new map replaces the
    sampler, built in the subscriber's thread so the control loop never waits for it."""

    def __init__(self, topic: str, make_sampler: Callable[[np.ndarray, float, tuple[float, float]], object]):
        self.topic, self.make_sampler = topic, make_sampler
        self.sampler = None
        self.ready = threading.Event()
        rospy.Subscriber(topic, OccupancyGrid, self._on_map, queue_size=1)

    def _on_map(self, msg: OccupancyGrid) -> None:
        from tb_slam.msg_conversion import from_occupancy_grid

        try:
            grid, spec = from_occupancy_grid(msg, rospy.resolve_name(self.topic))
            sampler = self.make_sampler(grid, spec.resolution, (spec.origin_x, spec.origin_y))
        except ValueError as exc:
            level = rospy.logwarn if self.sampler is not None else rospy.logerr
            level(f"{rospy.resolve_name(self.topic)}: no goals from this map ({exc}); keeping the previous one")
            return
        first = self.sampler is None
        self.sampler = sampler
        self.ready.set()
        if first:
            rospy.loginfo(f"goals from {rospy.resolve_name(self.topic)}: {sampler.describe()}")

    def wait_ready(self, timeout: float) -> None:
        if not self.ready.wait(timeout):
            raise RuntimeError(
                f"~goal_source is 'map' but no usable map on {rospy.resolve_name(self.topic)} within {timeout:.0f} s"
            )

    def __call__(self, rng: np.random.Generator, previous, robot):
        return self.sampler(rng, previous, robot)
