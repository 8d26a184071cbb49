"""The one-step shield (learner.blocked_actions): which actions would have collided within a control period."""

import math

import numpy as np
import pytest

from tb_common import burger
from tb_dql_agent.actions import ANGULAR, LINEAR
from tb_dql_agent.shield import OneStepShield

ANGLES = np.linspace(0.0, 2 * math.pi, 360, endpoint=False)


def wall_ahead(d: float) -> np.ndarray:
    """A straight wall across the LiDAR's +x axis at d (m): each beam's range to it, inf where it never meets it."""
    c = np.cos(ANGLES)
    r = np.full(ANGLES.shape, np.inf)
    r[c > 1e-9] = d / c[c > 1e-9]
    r[r > 3.5] = np.inf
    return r


def lidar_gap_after(action: int, d: float, period: float = 0.2) -> float:
    """The LiDAR's distance to the wall after driving `action` for the period: the closed form of the arc."""
    w, t = ANGULAR[action], period
    x = LINEAR * t if w == 0 else LINEAR / w * math.sin(w * t)
    x_lidar = x + math.cos(w * t) * burger.SCAN_X  # base frame at the start; the wall is at SCAN_X + d
    return burger.SCAN_X + d - x_lidar


@pytest.mark.parametrize("d", [0.135, 0.15, 0.16, 0.165, 0.2, 1.0])
def test_an_action_collides_exactly_when_its_arc_ends_the_step_inside_the_collision_distance(d):
    shield = OneStepShield(ANGLES, 0.13, 3.5, samples=1)
    got = shield.collides(wall_ahead(d))
    # a straight wall: the closest point to the LiDAR's end position is straight ahead of it, whatever the heading
    want = [lidar_gap_after(k, d) < 0.13 for k in range(5)]
    assert got.tolist() == want


def test_open_space_missing_returns_and_far_walls_block_nothing():
    shield = OneStepShield(ANGLES, 0.13, 3.5)
    assert not shield.collides(np.full(360, np.inf)).any()
    assert not shield.collides(np.where(np.arange(360) % 2, np.nan, 0.0)).any()  # NaN and 0: no returns
    assert not shield.collides(wall_ahead(0.5)).any()


def test_the_modes_store_none_the_proposal_or_every_colliding_action():
    shield = OneStepShield(ANGLES, 0.13, 3.5)
    ranges = wall_ahead(0.14)
    assert shield.collides(ranges).all()
    assert shield.blocked("none", 2, ranges) == []
    assert shield.blocked("proposed", 2, ranges) == [2]
    assert shield.blocked("all", 2, ranges) == [0, 1, 2, 3, 4]
    assert shield.blocked("proposed", 2, wall_ahead(1.0)) == []


def test_bad_shield_parameters_are_named():
    with pytest.raises(ValueError, match=r"shield: expected positive collision distance"):
        OneStepShield(ANGLES, 0.0, 3.5)
