"""SLAM on simulated tours of the maze, in-process: the filter against the simulator's ground truth."""

import dataclasses

import numpy as np
import pytest

from tb_bringup.slam_tour import run_tour
from tb_common.config import from_dict
from tb_slam.config import SlamConfig
from tb_slam.grid import GridSpec, resample
from tb_slam.metrics import ate, score_map
from tb_stage_sim.config import SimConfig
from tb_stage_sim.driver import MAZE_LOOP, MAZE_TOUR
from tb_stage_sim.raster import rasterize

CONFIG = SlamConfig(xmin=-1.0, ymin=-1.0, xmax=4.0, ymax=3.0)


def _truth(world):
    truth, (ox, oy) = rasterize(world, 0.05)
    core, _ = rasterize(world, 0.05, core=0.5)
    return truth, core, GridSpec(ox, oy, 0.05, truth.shape[1], truth.shape[0])


@pytest.fixture(scope="module")
def loop_run(maze, stress):
    return run_tour(maze, MAZE_LOOP, CONFIG, stress, seed=3)


def test_slam_corrects_odometry_drift_in_the_maze(loop_run):
    run = loop_run
    drift = np.hypot(*(run.odom[:, :2] - run.truth[:, :2]).T)
    assert drift.max() > 0.15, "the odometry noise should make raw odometry drift"
    assert ate(run.estimate, run.truth) < 0.05
    assert ate(run.estimate, run.truth) < 0.5 * ate(run.odom, run.truth)


def test_the_map_matches_the_worlds_raster(maze, loop_run):
    truth, core, spec = _truth(maze)
    estimate = resample(loop_run.slam.occupancy(), loop_run.slam.spec, spec)
    j, i = spec.cell_of(0.0, 0.0)
    score = score_map(estimate, truth, (int(j), int(i)), tolerance=1, core=core)
    assert score.f1 >= 0.95
    assert score.coverage > 0.95
    assert score.false_free <= 0.01  # the target: walls the DWA would drive through
    assert score.wall_gaps < 0.01


def test_updates_follow_the_gating_and_resample_only_when_needed(maze, stress):
    config = dataclasses.replace(CONFIG, temporal_update=-1.0, linear_update=0.3, angular_update=10.0)
    run = run_tour(maze, MAZE_TOUR, config, stress, seed=0)
    travelled = np.sum(np.hypot(*np.diff(run.odom[:, :2], axis=0).T))
    # one update per 0.3 m of odometry (plus the first scan)
    assert abs(run.slam.updates - 1 - travelled / 0.3) <= 2
    assert run.slam.last_report is not None and run.slam.last_report.neff >= 1.0


def test_same_seed_same_map_and_no_return_form_does_not_matter(maze):
    base = from_dict(SimConfig, {"lidar": {"no_return": "inf"}})
    zero = from_dict(SimConfig, {"lidar": {"no_return": "zero"}})
    a = run_tour(maze, MAZE_TOUR[:2], CONFIG, base, seed=5)
    b = run_tour(maze, MAZE_TOUR[:2], CONFIG, base, seed=5)
    c = run_tour(maze, MAZE_TOUR[:2], CONFIG, zero, seed=5)
    np.testing.assert_array_equal(a.slam.occupancy(), b.slam.occupancy())
    np.testing.assert_array_equal(a.estimate, b.estimate)
    np.testing.assert_array_equal(a.slam.occupancy(), c.slam.occupancy())
