"""RosEnv on a lockstep robot stand-in: one command per step, the observation after it, resets, goals, and the wait
while the arbiter holds the robot."""

import time

import pytest
import rospy
from geometry_msgs.msg import PoseStamped
from ros_fakes import PERIOD, FakePublisher, LockstepRobot, close

from tb_dql_agent.actions import command
from tb_dql_agent.env import EpisodeInterruptedError
from tb_dql_agent.ros.env import RosEnv
from tb_dql_agent.ros.pose import OdometryPose
from tb_dql_agent.ros.reset import NoReset, Reset, ServiceReset
from tb_dql_agent.ros.sync import StreamSync

FORWARD = 2  # the middle action: straight ahead


@pytest.fixture(autouse=True)
def wall_clock():
    """rospy's clock on wall time, as in a node without /use_sim_time: its throttled logs read it."""
    rospy.rostime.set_rostime_initialized(True)


def make(
    decide=None, reset: Reset | None = None, contacts: bool = False, collide_at=None, **kwargs
) -> tuple[RosEnv, LockstepRobot, FakePublisher]:
    streams = StreamSync(360, contacts, decide is not None, step_timeout=1.0, pair_timeout=0.2)
    streams.decision_timeout = 0.1
    robot = LockstepRobot(streams, decide, collide_at)
    cmd = FakePublisher(robot.on_cmd)
    env = RosEnv(streams, OdometryPose(), reset or NoReset(), cmd, FakePublisher(), **kwargs)
    return env, robot, cmd


def test_a_step_sends_the_actions_command_and_returns_the_next_scan_with_its_odometry():
    env, robot, cmd = make()
    env.reset()
    result = env.step(FORWARD)
    v, w = command(FORWARD)
    assert (cmd.sent[-1].linear.x, cmd.sent[-1].angular.z) == (v, w)
    assert close(result.pose[0], v * PERIOD) and not result.assisted
    assert env.streams.last_stamp == rospy.Time.from_sec(robot.t)
    assert env.beam_angles.shape == (360,)


def test_reset_none_takes_one_still_step():
    env, robot, cmd = make()
    ranges, pose = env.reset()
    assert len(cmd.sent) == 1 and cmd.sent[0].linear.x == 0.0
    assert ranges.shape == (360,) and robot.commands == 1


def test_reset_by_service_returns_the_observation_after_the_reset():
    class Teleport:
        def __call__(self) -> None:  # the simulator moves the robot home and publishes a fresh observation
            robot.x, robot.t = 0.0, robot.t + PERIOD
            robot.publish_observation()

    env, robot, cmd = make(reset=ServiceReset(Teleport(), "/stage_sim/reset"), contacts=True)
    env.reset()
    env.step(FORWARD)
    assert robot.x > 0
    _, pose = env.reset()
    assert pose[0] == 0.0 and len(cmd.sent) == 1  # no command: the service moved it


def test_contact_after_a_step():
    env, _, _ = make(contacts=True, collide_at=2)
    env.reset()
    assert not env.step(FORWARD).collided  # command 1
    assert env.step(FORWARD).collided  # command 2


def test_while_the_arbiter_holds_the_robot_the_command_is_sent_again():
    env, robot, cmd = make(decide=lambda k: "stop" if 1 <= k <= 3 else "dqn")
    env.reset()  # command 0
    started = time.monotonic()
    result = env.step(FORWARD)
    assert robot.controllers == ["dqn", "stop", "stop", "stop", "dqn"]
    assert all(m.linear.x == command(FORWARD)[0] for m in cmd.sent[1:])
    assert not result.assisted and close(result.pose[0], command(FORWARD)[0] * PERIOD)
    assert time.monotonic() - started < 1.0


def test_an_arbiter_that_holds_the_robot_too_long_interrupts_the_episode():
    env, _, _ = make(decide=lambda k: "dqn" if k == 0 else "stop", stop_timeout=0.3)
    env.reset()
    with pytest.raises(EpisodeInterruptedError, match="the arbiter held the robot for 0.3 s: no scan for 0.8 s"):
        env.step(FORWARD)


def test_a_collision_while_held_ends_the_wait():
    env, robot, _ = make(decide=lambda k: "dqn" if k == 0 else "stop", contacts=True, collide_at=1)
    env.reset()
    result = env.step(FORWARD)
    assert result.collided and result.assisted and result.executed is None and robot.commands == 2


def test_a_person_holds_the_robot_as_long_as_they_like_and_the_step_is_theirs():
    # Held for longer than the arbiter's own stops may last: no interruption, and the step is marked held.
    env, robot, cmd = make(decide=lambda k: "held" if 1 <= k <= 6 else "dqn", stop_timeout=0.3)
    env.reset()
    result = env.step(FORWARD)
    assert robot.controllers == ["dqn"] + ["held"] * 6 + ["dqn"]
    assert result.held and not result.assisted
    assert close(result.pose[0], -0.06 + command(FORWARD)[0] * PERIOD)  # where the person left it, then one step
    assert not env.step(FORWARD).held


def test_a_step_the_dwa_drove_is_assisted_with_what_was_sent():
    env, _, _ = make(decide=lambda k: "dwa" if k == 1 else "dqn")
    env.reset()
    result = env.step(FORWARD)
    assert result.assisted and result.executed == command(FORWARD)
    assert not env.step(FORWARD).assisted


def test_no_decision_counts_a_dqn_step():
    env, robot, _ = make(decide=lambda k: "dqn")
    env.reset()
    env.streams.decisions = []
    robot.decide = None  # the arbiter's state topic went quiet
    assert not env.step(FORWARD).assisted


def test_a_goal_goes_out_in_the_goal_frame_with_the_stamp_of_the_last_scan():
    calls = []

    def set_goal(point) -> None:
        calls.append((point.x, point.y))
        raise rospy.ServiceException("service [/stage_sim/set_goal] unavailable")  # only warned

    env, _, _ = make(set_goal=set_goal, goal_frame="map")
    env.reset()
    env.set_goal((1.5, -0.5))
    msg: PoseStamped = env.goal_pub.sent[-1]
    assert msg.header.frame_id == "map" and msg.header.stamp == env.streams.last_stamp
    assert (msg.pose.position.x, msg.pose.position.y, msg.pose.orientation.w) == (1.5, -0.5, 1.0)
    assert calls == [(1.5, -0.5)]


def test_wait_ready_waits_for_the_sensors_then_the_reset():
    class Unready(NoReset):
        def wait_ready(self, timeout: float) -> None:
            raise RuntimeError("~reset is 'drive' but no drive_home action server answered")

    env, _, _ = make(reset=Unready())
    with pytest.raises(RuntimeError, match="drive_home"):
        env.wait_ready(0.2)
    env, _, _ = make()
    env.wait_ready(0.2)


def test_behind_the_arbiter_wait_ready_also_waits_for_its_goal_subscription():
    class Connecting(FakePublisher):
        def __init__(self) -> None:
            super().__init__(connections=0)
            self.asked = 0

        def get_num_connections(self) -> int:
            self.asked += 1
            return int(self.asked > 3)  # the arbiter's subscription connects on the 4th look

    env, _, _ = make(decide=lambda cmd: None)
    env.goal_pub = Connecting()
    env.wait_ready(1.0)
    assert env.goal_pub.asked == 4
    alone, _, _ = make()  # no arbiter: nobody needs to hear the goal first
    alone.goal_pub = Connecting()
    alone.wait_ready(1.0)
    assert alone.goal_pub.asked == 0
