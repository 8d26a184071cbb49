import math

import numpy as np
import pytest

from tb_dql_agent.goals import MapGoalSampler, PointGoalSampler, clear_cells, connected_to, parse_points
from tb_stage_sim.raster import rasterize
from tb_stage_sim.world import load_world


def test_point_sampler_draws_from_the_list_with_the_separation_rules():
    points = [(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 2.0)]
    sampler = PointGoalSampler(points, min_separation=1.5, min_robot_distance=0.5)
    rng = np.random.default_rng(0)
    previous, seen = None, set()
    for _ in range(200):
        g = sampler(rng, previous, (0.0, 0.0))
        assert g in points and g != (0.0, 0.0)
        if previous is not None:
            assert math.dist(g, previous) >= 1.5
        seen.add(g)
        previous = g
    assert seen == {(1.0, 0.0), (2.0, 0.0), (2.0, 2.0)}


def test_point_sampler_that_cannot_satisfy_the_rules_says_so():
    sampler = PointGoalSampler([(0.0, 0.0)], min_separation=1.0, min_robot_distance=0.5, max_tries=50)
    with pytest.raises(ValueError, match="goal list of 1 points: no goal 1.0 m from the previous one"):
        sampler(np.random.default_rng(0), None, (0.0, 0.0))


@pytest.mark.parametrize(
    "value, message",
    [
        ([], "expected a non-empty list"),
        ("1,2", "expected a non-empty list"),
        ([[1.0, 2.0], [1.0]], r"goals\[1\]: expected \[x, y\]"),
        ([[1.0, float("nan")]], r"goals\[0\]: expected \[x, y\] with finite numbers"),
        ([[True, 1.0]], r"goals\[0\]"),
    ],
)
def test_bad_goal_lists_name_the_entry(value, message):
    with pytest.raises(ValueError, match=message):
        parse_points(value, "goals")


def room_map() -> np.ndarray:
    """40 x 60 cells at 5 cm: a walled room, an unknown corner and a free pocket outside the room."""
    grid = np.full((40, 60), -1, dtype=np.int8)
    grid[2:30, 2:40] = 100
    grid[3:29, 3:39] = 0
    grid[3:12, 30:39] = -1  # not yet seen
    grid[32:39, 45:58] = 0  # free cells seen through a gap: not reachable from home
    return grid


def test_map_sampler_keeps_clearance_to_walls_and_unknown_and_stays_reachable():
    grid, res, origin = room_map(), 0.05, (-0.5, -0.5)
    sampler = MapGoalSampler(grid, res, origin, 0.3, 0.105, (0.0, 0.0), 0.5, 0.3)
    rng = np.random.default_rng(2)
    previous = None
    for _ in range(300):
        x, y = sampler(rng, previous, (0.0, 0.0))
        col, row = int((x - origin[0]) / res), int((y - origin[1]) / res)
        assert 3 <= row < 29 and 3 <= col < 39, "goal outside the room"
        # Every cell within the clearance is known free.
        r = math.ceil(0.3 / res)
        window = grid[row - r : row + r + 1, col - r : col + r + 1]
        yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
        assert (window[yy**2 + xx**2 <= r * r] == 0).all()
        if previous is not None:
            assert math.dist((x, y), previous) >= 0.5
        previous = (x, y)


def test_map_sampler_on_the_maze_raster_draws_only_inside_the_maze():
    world = load_world("maze_physical")
    grid, origin = rasterize(world, 0.05)
    sampler = MapGoalSampler(grid, 0.05, origin, 0.25, 0.105, world.spawn[:2], 1.0, 0.5)
    rng = np.random.default_rng(0)
    goals = [sampler(rng, None, (0.0, 0.0)) for _ in range(300)]
    x0, y0, x1, y1 = world.bounds
    # The raster's margin outside the outer walls is free but unreachable: never a goal there.
    assert all(x0 < x < x1 and y0 < y < y1 for x, y in goals)
    assert min(world.clearance(x, y) for x, y in goals) >= 0.25 - 0.05
    # Both sides of the interior walls are used.
    assert any(x < 1.0 for x, _ in goals) and any(1.05 < x < 2.15 for x, _ in goals) and any(x > 2.25 for x, _ in goals)


def test_map_sampler_bad_maps_are_clear_errors():
    with pytest.raises(ValueError, match="non-empty 2D grid"):
        MapGoalSampler(np.zeros((0, 4)), 0.05, (0, 0), 0.3, 0.1, (0, 0), 1, 0.5)
    with pytest.raises(ValueError, match="resolution must be > 0"):
        MapGoalSampler(np.zeros((4, 4)), 0.0, (0, 0), 0.3, 0.1, (0, 0), 1, 0.5)
    with pytest.raises(ValueError, match="no free cell with 0.1 m clearance"):
        MapGoalSampler(np.full((10, 10), -1), 0.05, (0, 0), 0.3, 0.1, (0, 0), 1, 0.5)
    tiny = np.zeros((12, 12), dtype=np.int8)
    with pytest.raises(ValueError, match="no reachable free cell with 0.5 m clearance"):
        MapGoalSampler(tiny, 0.05, (0, 0), 0.5, 0.1, (0.3, 0.3), 1, 0.5)


def test_clearance_and_connectivity_helpers():
    free = np.ones((7, 7), dtype=bool)
    free[3, 3] = False
    clear = clear_cells(free, 1)
    assert not clear[2:5, 3].any() and not clear[3, 2:5].any() and clear[2, 2]  # a disk, not a square
    assert not clear[0].any()  # the outside is not free
    wall = np.ones((5, 5), dtype=bool)
    wall[:, 2] = False
    region = connected_to(wall, (0, 0))
    assert region[:, :2].all() and not region[:, 2:].any()
