import dataclasses

import numpy as np
import pytest

from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_slam.grid import GridSpec, cells_from_grid
from tb_stage_sim.config import SimConfig
from tb_stage_sim.driver import MAZE_TOUR, WaypointFollower
from tb_stage_sim.lidar import Lidar
from tb_stage_sim.raster import rasterize
from tb_stage_sim.simulator import Simulator

CONFIG = SlamConfig(xmin=-1.0, ymin=-1.0, xmax=4.0, ymax=3.0)


def _truth(world):
    truth, (ox, oy) = rasterize(world, 0.05)
    core, _ = rasterize(world, 0.05, core=0.5)
    return truth, core, GridSpec(ox, oy, 0.05, truth.shape[1], truth.shape[0])


def test_localization_on_a_saved_map_tracks_the_robot(maze, stress):
    truth, _, spec = _truth(maze)
    sim = Simulator(maze, stress, seed=2)
    lidar = stress.lidar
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


def test_localization_takes_lds02_scans_whose_beam_count_changes_every_scan(maze, stress):
    # The LDS-02 publishes 230-260 beams a scan, 2 pi / n apart: each scan here is cast at its own count.
    truth, _, spec = _truth(maze)
    sim = Simulator(maze, stress, seed=3)
    lidar = stress.lidar
    slam = GridSlam(
        CONFIG, sensor=(lidar.mount_x, lidar.mount_y, 0.0), seed=3, static_map=(cells_from_grid(truth), spec),
        initial_pose=(0.0, 0.0, 0.0),
    )  # fmt: skip
    rng = np.random.default_rng(3)
    follower = WaypointFollower(MAZE_TOUR[:6], linear=0.15)
    errors, counts = [], set()
    while not follower.done:
        n = int(rng.integers(230, 261))
        counts.add(n)
        lds02 = Lidar(dataclasses.replace(lidar, beams=n))
        p, o = sim.pose, sim.odom_pose
        ranges = lds02.measure(p.x, p.y, p.yaw, maze, rng)
        slam.process((o.x, o.y, o.yaw), sim.time, slam.beams(ranges, 0.0, 2 * np.pi / n, lidar.range_min, 3.5))
        m2o = slam.map_to_odom()
        c, s = np.cos(m2o[2]), np.sin(m2o[2])
        errors.append(np.hypot(m2o[0] + c * o.x - s * o.y - p.x, m2o[1] + s * o.x + c * o.y - p.y))
        sim.step(*follower.command(p.x, p.y, p.yaw))
    assert len(counts) > 20 and slam.updates > 10
    assert np.sqrt(np.mean(np.square(errors[10:]))) < 0.05


def test_a_localizing_filter_continued_from_its_state_updates_as_the_uninterrupted_one(maze, stress):
    truth, _, spec = _truth(maze)
    lidar = stress.lidar

    def filter_() -> GridSlam:
        return GridSlam(CONFIG, (lidar.mount_x, lidar.mount_y, 0.0), 4, (cells_from_grid(truth), spec), (0, 0, 0))

    def feed(slam: GridSlam, sim: Simulator, steps: int) -> None:
        for _ in range(steps):
            o = sim.odom_pose
            beams = slam.beams(sim.scan(), lidar.angle_min, lidar.angle_increment, lidar.range_min, lidar.range_max)
            slam.process((o.x, o.y, o.yaw), sim.time, beams)
            sim.step(0.1, 0.3)

    sim, straight = Simulator(maze, stress, seed=4), filter_()
    feed(straight, sim, 40)
    state, sim_state = straight.state_dict(), sim.state_dict()
    feed(straight, sim, 40)
    resumed, sim = filter_(), Simulator(maze, stress, seed=99)
    resumed.load_state_dict(state)
    sim.load_state_dict(sim_state)
    feed(resumed, sim, 40)
    assert straight.updates == resumed.updates > 10
    np.testing.assert_array_equal(resumed.poses, straight.poses)
    np.testing.assert_array_equal(resumed.map_to_odom(), straight.map_to_odom())
    with pytest.raises(ValueError, match="slam state: 'poses' expected finite values of shape"):
        resumed.load_state_dict({**state, "poses": [[0.0, 0.0, float("nan")]] * CONFIG.particles})
    with pytest.raises(ValueError, match="slam state: missing 'counters'"):
        resumed.load_state_dict({k: v for k, v in state.items() if k != "counters"})
    with pytest.raises(ValueError, match="only a localizing filter"):
        GridSlam(CONFIG).state_dict()
