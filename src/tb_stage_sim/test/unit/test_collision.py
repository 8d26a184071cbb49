import math

import pytest
from sim_helpers import make_world

from tb_stage_sim.config import SimConfig
from tb_stage_sim.simulator import Pose2D, Simulator


def test_robot_stops_at_contact_with_a_wall():
    world = make_world(walls=[[1.0, -2.0, 1.0, 2.0]])
    sim = Simulator(world)
    hits = [sim.step(0.22, 0.0) for _ in range(40)]
    first = next(i for i, h in enumerate(hits) if h.collided)
    assert sim.pose.x == pytest.approx(1.0 - 0.105, abs=1e-7)
    assert sim.clearance() == pytest.approx(0.0, abs=1e-7)
    assert hits[first].contact == pytest.approx((1.0, 0.0), abs=1e-7)
    assert sim.velocity == (0.0, 0.0) or sim.velocity[0] < 0.22


def test_touching_robot_can_turn_and_back_off():
    world = make_world(walls=[[1.0, -2.0, 1.0, 2.0]])
    sim = Simulator(world)
    sim.teleport(Pose2D(1.0 - 0.105, 0.0, 0.0))
    assert not sim.step(0.0, 2.0).collided
    assert sim.pose.yaw == pytest.approx(0.4)
    sim.teleport(Pose2D(1.0 - 0.105, 0.0, math.pi))
    assert not sim.step(0.2, 0.0).collided
    assert sim.pose.x == pytest.approx(1.0 - 0.105 - 0.04)


def test_circle_obstacle():
    world = make_world(circles=[{"center": [1.0, 0.0], "radius": 0.2}])
    sim = Simulator(world)
    while not sim.step(0.22, 0.0).collided:
        assert sim.pose.x < 1.0
    assert sim.pose.x == pytest.approx(1.0 - 0.2 - 0.105, abs=1e-7)


def test_fast_robot_cannot_tunnel_through_a_thin_wall():
    world = make_world(boxes=[{"center": [0.6, 0.0], "size": [0.005, 2.0]}])
    config = SimConfig(control_period=1.0, substeps=10, max_linear=5.0)
    sim = Simulator(world, config)
    sim.step(5.0, 0.0)
    assert sim.pose.x < 0.6 - 0.105 + 1e-7


def test_teleport_into_geometry_is_refused():
    from tb_stage_sim.errors import WorldError

    world = make_world(boxes=[{"center": [1.0, 1.0], "size": [0.5, 0.5]}])
    sim = Simulator(world)
    with pytest.raises(WorldError, match="not free"):
        sim.teleport(Pose2D(1.0, 1.0, 0.0))
    with pytest.raises(WorldError, match="finite"):
        sim.teleport(Pose2D(float("nan"), 0.0, 0.0))
    assert (sim.pose.x, sim.pose.y) == (0.0, 0.0)
