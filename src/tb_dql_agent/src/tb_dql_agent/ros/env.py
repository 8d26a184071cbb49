"""The training loop's robot, seen through ROS topics: one action per scan, the observation after it put together
by stamp (sync), the pose from odometry or tf (pose), resets by a pluggable strategy (reset). The publishers and the
set_goal service are handed in (tb_dql_agent.ros.graph makes them), so the loop runs in a test against fakes."""

from __future__ import annotations

import math
import threading
import time
from collections.abc import Callable, Sequence
from typing import Protocol

import numpy as np
import rospy
from geometry_msgs.msg import Point, PoseStamped, Twist
from nav_msgs.msg import Odometry

from tb_dql_agent.actions import command
from tb_dql_agent.env import EpisodeInterruptedError, Pose, StepResult
from tb_dql_agent.ros.reset import Reset
from tb_dql_agent.ros.sync import StreamSync
from tb_msgs.msg import ArbiterState


class Publisher(Protocol):
    def publish(self, msg: object) -> None: ...

    def get_num_connections(self) -> int: ...


class RosEnv:
    def __init__(
        self,
        streams: StreamSync,
        pose: Callable[[Odometry], Pose],
        reset: Reset,
        cmd_pub: Publisher,
        goal_pub: Publisher,
        set_goal: Callable[[Point], object] | None = None,
        goal_frame: str = "odom",
        base_frame: str = "base_footprint",
        stop_timeout: float = 30.0,
        handles: Sequence[object] = (),
    ):
        self.streams, self.pose, self.resetter = streams, pose, reset
        self.cmd_pub, self.goal_pub, self.set_goal_proxy = cmd_pub, goal_pub, set_goal
        self.goal_frame, self.base_frame = goal_frame, base_frame
        self.stop_timeout = stop_timeout  # wall s the arbiter may hold the robot stopped before the episode is given up
        self.handles = tuple(handles)  # the subscriptions and tf listener feeding `streams` live as long as this
        beams = streams.beams
        self.beam_angles = 2.0 * math.pi / beams * np.arange(beams)

    def wait_ready(self, timeout: float = 60.0) -> None:
        odom = self.streams.wait_ready(timeout)
        # In lockstep a command or a goal sent before the arbiter's subscription is connected arrives late or not at
        # all: the arbiter would steer the first episode's takeovers to no goal (1 m ahead) for a while.
        publishers = [self.cmd_pub, *([self.goal_pub] if self.streams.use_arbiter else [])]
        for _ in range(int(timeout / 0.05)):
            if all(p.get_num_connections() > 0 for p in publishers):
                break
            threading.Event().wait(0.05)
        child = odom.child_frame_id
        if child and child != self.base_frame:
            rospy.logwarn(f"/odom: child_frame_id is '{child}', expected ~base_frame '{self.base_frame}'")
        self.resetter.wait_ready(timeout)

    def _observe(self, stamp: rospy.Time, after_step: bool = True) -> tuple[np.ndarray, Pose, bool]:
        obs = self.streams.observation_after(stamp, after_step)
        if not obs.paired:
            rospy.logwarn_throttle(
                10.0, f"scan at {obs.stamp.to_sec():.2f}: no odometry/contact of that time within 1 s; using the latest"
            )
        return obs.ranges, self.pose(obs.odom), obs.collided

    def reset(self) -> tuple[np.ndarray, Pose]:
        stamp = self.resetter(self.streams, lambda: self.publish_cmd(0.0, 0.0))
        ranges, pose, _ = self._observe(stamp, after_step=False)
        return ranges, pose

    def publish_cmd(self, v: float, w: float) -> None:
        msg = Twist()
        msg.linear.x, msg.angular.z = v, w
        self.cmd_pub.publish(msg)

    def step(self, action: int) -> StepResult:
        stamp = self.streams.last_stamp
        sent = self.streams.decisions_received
        self.publish_cmd(*command(action))
        ranges, pose, collided = self._observe(stamp)
        if not self.streams.use_arbiter:
            return StepResult(ranges, pose, collided)
        state = self.streams.decision(stamp, sent)
        # The arbiter holds the robot while a sensor or SLAM is missing: wait (asking again, which in lockstep is
        # what steps the simulator) instead of playing the episode on with a robot that does not move. A person's
        # hold (e-stop, teleop) lasts as long as they want: no time limit, and the step is theirs, not the DQN's.
        give_up = time.monotonic() + self.stop_timeout
        held = False
        waiting = (ArbiterState.STOP, ArbiterState.HELD)
        while state is not None and state.controller in waiting and not collided:
            if state.controller == ArbiterState.HELD:
                held = True
                give_up = time.monotonic() + self.stop_timeout
                rospy.logwarn_throttle(5.0, f"{state.reason}: the episode is paused")
            else:
                rospy.logwarn_throttle(5.0, f"the arbiter holds the robot ({state.reason}); waiting")
            if rospy.is_shutdown():
                raise EpisodeInterruptedError("shut down while the robot was held")
            if time.monotonic() > give_up:
                raise EpisodeInterruptedError(f"the arbiter held the robot for {self.stop_timeout} s: {state.reason}")
            threading.Event().wait(0.1)
            stamp = self.streams.last_stamp
            sent = self.streams.decisions_received
            self.publish_cmd(*command(action))
            ranges, pose, collided = self._observe(stamp)
            state = self.streams.decision(stamp, sent)
        if held:
            return StepResult(ranges, pose, collided, held=True)
        if state is None:
            rospy.logwarn_throttle(10.0, f"no arbiter decision stamped {stamp.to_sec():.2f}; counting a DQN step")
            return StepResult(ranges, pose, collided)
        if state.controller == ArbiterState.DQN:
            return StepResult(ranges, pose, collided)
        if state.controller == ArbiterState.STOP:  # nothing was driven: nothing to learn as an action
            return StepResult(ranges, pose, collided, True, None)
        return StepResult(ranges, pose, collided, True, (state.cmd.linear.x, state.cmd.angular.z))

    def set_goal(self, goal: tuple[float, float]) -> None:
        msg = PoseStamped()
        msg.header.stamp = self.streams.last_stamp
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
