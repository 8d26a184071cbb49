import math

import pytest
from sim_helpers import make_world

from tb_common import burger
from tb_stage_sim.config import SimConfig
from tb_stage_sim.kinematics import check_command, integrate_arc, wrap_angle
from tb_stage_sim.simulator import Pose2D, Simulator


def closed_form_arc(v, w, t):
    """Start at the origin facing +x: centre of rotation at (0, v/w)."""
    r = v / w
    return r * math.sin(w * t), r * (1 - math.cos(w * t)), wrap_angle(w * t)


@pytest.mark.parametrize("v,w,t", [(0.15, 1.5, 0.2), (0.15, -0.75, 3.0), (0.22, 2.84, 1.1), (0.1, 1e-3, 2.0)])
def test_arc_matches_closed_form(v, w, t):
    x, y, th = integrate_arc(0.0, 0.0, 0.0, v, w, t)
    ex, ey, eth = closed_form_arc(v, w, t)
    assert x == pytest.approx(ex, abs=1e-12)
    assert y == pytest.approx(ey, abs=1e-12)
    assert th == pytest.approx(eth, abs=1e-12)


def test_straight_and_in_place():
    assert integrate_arc(1.0, 2.0, math.pi / 2, 0.2, 0.0, 1.0) == pytest.approx((1.0, 2.2, math.pi / 2), abs=1e-15)
    x, y, th = integrate_arc(1.0, 2.0, 0.0, 0.0, 1.0, 0.5)
    assert (x, y) == (1.0, 2.0) and th == pytest.approx(0.5)


def test_tiny_angular_velocity_is_continuous():
    straight = integrate_arc(0.0, 0.0, 0.3, 0.2, 0.0, 1.0)
    nearly = integrate_arc(0.0, 0.0, 0.3, 0.2, 1e-9, 1.0)
    assert nearly == pytest.approx(straight, abs=1e-8)


def test_splitting_an_arc_changes_nothing():
    one = integrate_arc(0.0, 0.0, 0.0, 0.15, 1.5, 2.0)
    pose = (0.0, 0.0, 0.0)
    for _ in range(100):
        pose = integrate_arc(*pose, 0.15, 1.5, 0.02)
    assert pose == pytest.approx(one, abs=1e-12)


def test_simulator_follows_the_arc_over_many_periods():
    world = make_world()
    sim = Simulator(world)
    for _ in range(25):  # 5 s at 0.2 s per period
        result = sim.step(0.15, 0.75)
        assert not result.collided
    ex, ey, eth = closed_form_arc(0.15, 0.75, 5.0)
    assert (sim.pose.x, sim.pose.y, sim.pose.yaw) == pytest.approx((ex, ey, eth), abs=1e-12)
    assert sim.time_ns == 25 * 200_000_000


def test_odometry_equals_truth_without_noise():
    world = make_world(spawn=[0.5, -0.5, 1.0])
    sim = Simulator(world)
    for _ in range(30):
        sim.step(0.2, -0.5)
    # odom is anchored at the spawn pose
    from tb_common.se2 import compose

    back = compose(Pose2D(0.5, -0.5, 1.0), sim.odom_pose)
    assert back == pytest.approx((sim.pose.x, sim.pose.y, sim.pose.yaw), abs=1e-12)


def test_check_command():
    assert check_command(0.1, -0.5, 0.22, 2.84).problem == ""
    nan = check_command(float("nan"), 0.0, 0.22, 2.84)
    assert (nan.linear, nan.angular) == (0.0, 0.0) and "non-finite" in nan.problem
    big = check_command(1.0, -9.0, 0.22, 2.84)
    assert (big.linear, big.angular) == (0.22, -2.84) and "clamped" in big.problem


def test_wheel_limits_clamp_each_wheel_as_the_firmware():
    # The paper's hard turn: wheels 0.15 -/+ 1.5 * 0.08 = 0.03 and 0.27 m/s; the outer one is held at 0.2097.
    hard = check_command(0.15, 1.5, 0.22, 2.84, burger.MAX_WHEEL)
    assert hard.wheel_limited and hard.problem == ""  # what the robot does, not a bad command
    assert hard.linear == pytest.approx((0.03 + burger.MAX_WHEEL) / 2)
    assert hard.angular == pytest.approx((burger.MAX_WHEEL - 0.03) / 0.16)
    assert hard.angular / 1.5 == pytest.approx(0.749, abs=1e-3)  # a quarter slower turn, on a different arc
    gentle = check_command(0.15, 0.7, 0.22, 2.84, burger.MAX_WHEEL)  # wheels 0.094 and 0.206: within
    assert not gentle.wheel_limited and (gentle.linear, gentle.angular) == (0.15, 0.7)
    assert check_command(0.15, 0.75, 0.22, 2.84, burger.MAX_WHEEL).angular == pytest.approx(0.748, abs=1e-3)
    spin = check_command(0.0, -2.84, 0.22, 2.84, burger.MAX_WHEEL)  # in place: still in place, slower
    assert spin.linear == pytest.approx(0.0, abs=1e-15) and spin.angular == pytest.approx(-burger.MAX_WHEEL / 0.08)
    assert not check_command(0.15, 1.5, 0.22, 2.84).wheel_limited  # 0: no limit (Gazebo)


def test_simulator_with_wheel_limits_drives_the_slower_arc():
    world = make_world()
    limited = Simulator(world, SimConfig(max_wheel_speed=burger.MAX_WHEEL))
    result = limited.step(0.15, 1.5)
    assert result.driven is not None and result.command_problem == ""
    ex, ey, eth = closed_form_arc(*result.driven, 0.2)
    assert (limited.pose.x, limited.pose.y, limited.pose.yaw) == pytest.approx((ex, ey, eth), abs=1e-12)
    assert Simulator(world).step(0.15, 1.5).driven is None


def test_a_simulator_continued_from_its_state_moves_as_the_uninterrupted_one():
    from tb_stage_sim.config import noise_profile
    from tb_stage_sim.errors import WorldError

    world, noisy = make_world(spawn=[0.5, -0.5, 1.0]), noise_profile("stress")
    straight = Simulator(world, noisy, seed=5)
    for _ in range(10):
        straight.step(0.1, 0.4)
    state = straight.state_dict()
    resumed = Simulator(world, noisy, seed=6)
    resumed.load_state_dict(state)
    for sim in (straight, resumed):
        for _ in range(10):
            sim.step(0.12, -0.3)
    assert (resumed.pose, resumed.odom_pose, resumed.velocity) == (straight.pose, straight.odom_pose, straight.velocity)
    assert resumed.time_ns == straight.time_ns and (resumed.scan() == straight.scan()).all()
    with pytest.raises(WorldError, match=r"simulator state: 'pose' expected 3 finite numbers, got \[0.0, nan, 0.0\]"):
        resumed.load_state_dict({**state, "pose": [0.0, float("nan"), 0.0]})
