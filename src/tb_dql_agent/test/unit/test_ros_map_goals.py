"""Goals on the latest map: an OccupancyGrid built here replaces the sampler, a bad one keeps the previous."""

import numpy as np
import pytest
from nav_msgs.msg import OccupancyGrid

from tb_dql_agent.goals import MapGoalSampler
from tb_dql_agent.ros.map_goals import MapGoals


def grid_msg(size: int = 40, resolution: float = 0.05, origin: float = -1.0) -> OccupancyGrid:
    cells = np.zeros((size, size), np.int8)
    cells[0, :] = cells[-1, :] = cells[:, 0] = cells[:, -1] = 100
    msg = OccupancyGrid()
    msg.header.frame_id = "map"
    msg.info.resolution, msg.info.width, msg.info.height = resolution, size, size
    msg.info.origin.position.x = msg.info.origin.position.y = origin
    msg.info.origin.orientation.w = 1.0
    msg.data = cells.ravel().tolist()
    return msg


def make(grid, resolution, origin) -> MapGoalSampler:
    return MapGoalSampler(grid, resolution, origin, 0.2, 0.105, (0.0, 0.0), 0.5, 0.3)


def test_goals_come_from_the_free_space_of_the_latest_map():
    goals = MapGoals("/map", make)
    goals.on_map(grid_msg())
    goals.wait_ready(0.0)
    first = goals.sampler
    x, y = goals(np.random.default_rng(0), None, (0.0, 0.0))
    assert -0.8 <= x <= 0.8 and -0.8 <= y <= 0.8  # clear of the walls by 0.2 m
    goals.on_map(grid_msg(size=60, origin=-1.5))
    assert goals.sampler is not first


def test_a_bad_map_keeps_the_previous_sampler():
    goals = MapGoals("/map", make)
    goals.on_map(grid_msg())
    first = goals.sampler
    bad = grid_msg()
    bad.data = bad.data[:-1]
    goals.on_map(bad)
    assert goals.sampler is first


def test_no_usable_map_in_time_names_the_topic():
    goals = MapGoals("/slam/map", make)
    bad = grid_msg()
    bad.info.resolution = 0.0
    goals.on_map(bad)
    with pytest.raises(RuntimeError, match="no usable map on /slam/map within 0 s"):
        goals.wait_ready(0.01)
