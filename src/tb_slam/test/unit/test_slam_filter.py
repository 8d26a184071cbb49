import dataclasses

import numpy as np
import pytest

from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_slam.grid import GridSpec, cells_from_grid, resample
from tb_slam.metrics import ate, score_map
from tb_slam.simrun import run_tour
from tb_stage_sim.config import SimConfig, from_dict
from tb_stage_sim.driver import MAZE_LOOP, MAZE_TOUR, WaypointFollower
from tb_stage_sim.raster import rasterize
from tb_stage_sim.simulator import Simulator

CONFIG = SlamConfig(xmin=-1.0, ymin=-1.0, xmax=4.0, ymax=3.0)


def _truth(world):
    truth, (ox, oy) = rasterize(world, 0.05)
    core, _ = rasterize(world, 0.05, core=0.5)
    return truth, core, GridSpec(ox, oy, 0.05, truth.shape[1], truth.shape[0])


@pytest.fixture(scope="module")
def loop_run(maze, realistic):
    return run_tour(maze, MAZE_LOOP, CONFIG, realistic, seed=3)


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


def test_updates_follow_the_gating_and_resample_only_when_needed(maze, realistic):
    config = dataclasses.replace(CONFIG, temporal_update=-1.0, linear_update=0.3, angular_update=10.0)
    run = run_tour(maze, MAZE_TOUR, config, realistic, seed=0)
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


def test_localization_on_a_saved_map_tracks_the_robot(maze, realistic):
    truth, _, spec = _truth(maze)
    sim = Simulator(maze, realistic, seed=2)
    lidar = realistic.lidar
    start = (0.05, -0.04, 0.05)  # a wrong initial guess, as a user's would be
    slam = GridSlam(
        dataclasses.replace(CONFIG, initial_spread_xy=0.05, initial_spread_yaw=0.05),
        sensor=(lidar.mount_x, lidar.mount_y, 0.0),
        seed=2,
        static_map=(cells_from_grid(truth), spec),
        initial_pose=start,
    )
    follower = WaypointFollower(MAZE_TOUR, linear=0.15)
    errors, drift = [], []
    while not follower.done:
        o = sim.odom_pose
        beams = slam.beams(sim.scan(), lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)
        slam.process((o.x, o.y, o.yaw), sim.time, beams)
        p = sim.pose
        m2o = slam.map_to_odom()
        c, s = np.cos(m2o[2]), np.sin(m2o[2])
        est = (m2o[0] + c * o.x - s * o.y, m2o[1] + s * o.x + c * o.y)
        errors.append(np.hypot(est[0] - p.x, est[1] - p.y))
        drift.append(np.hypot(o.x - p.x, o.y - p.y))
        sim.step(*follower.command(p.x, p.y, p.yaw))
    assert slam.updates > 50
    assert np.sqrt(np.mean(np.square(errors[20:]))) < 0.05
    assert max(drift) > 0.1
    assert (slam.maps.shape[0], slam.maps[0, ..., 1].sum()) == (1, cells_from_grid(truth)[..., 1].sum())


def test_localization_needs_an_initial_pose(maze):
    truth, _, spec = _truth(maze)
    with pytest.raises(ValueError, match="initial pose"):
        GridSlam(CONFIG, static_map=(cells_from_grid(truth), spec))


def test_non_finite_odometry_is_refused_without_touching_the_filter(maze):
    slam = GridSlam(CONFIG)
    beams = slam.beams([1.0] * 360, 0.0, 2 * np.pi / 360, 0.12, 3.5)
    slam.process((0.0, 0.0, 0.0), 0.0, beams)
    before = slam.poses.copy()
    with pytest.raises(ValueError, match="finite"):
        slam.process((np.nan, 0.0, 0.0), 0.2, beams)
    np.testing.assert_array_equal(slam.poses, before)


def test_a_filter_without_its_trajectory_keeps_no_history_and_the_same_estimate(maze):
    """The node runs for hours: it keeps no per-update history, and its estimate is the same as with it."""
    a = GridSlam(CONFIG, seed=3)
    b = GridSlam(CONFIG, seed=3, keep_trajectory=False)
    config = SimConfig()
    sim, lidar = Simulator(maze, config, seed=3), config.lidar
    follower = WaypointFollower(MAZE_TOUR[:2], linear=0.15)
    for _ in range(60):
        o = sim.odom_pose
        for slam in (a, b):
            beams = slam.beams(sim.scan(), lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)
            slam.process((o.x, o.y, o.yaw), sim.time, beams)
        p = sim.pose
        sim.step(*follower.command(p.x, p.y, p.yaw))
    np.testing.assert_array_equal(a.map_to_odom(), b.map_to_odom())
    assert len(a._tree) == a.updates > 5 and b._tree == []
    with pytest.raises(ValueError, match="keep_trajectory"):
        b.best_trajectory()
