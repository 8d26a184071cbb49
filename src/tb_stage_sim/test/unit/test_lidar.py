import math

import numpy as np
import pytest
from sim_helpers import make_world, noiseless

from tb_common.config import ConfigError
from tb_stage_sim.config import LidarConfig, OdometryNoiseConfig, SimConfig
from tb_stage_sim.simulator import Pose2D, Simulator


def test_scan_from_arena_centre(arena):
    sim = Simulator(arena, noiseless())
    r = sim.scan()
    assert r.dtype == np.float32 and r.shape == (360,)
    # base_scan sits 0.032 m behind the centre: beam 0 (forward) sees the wall at 2.032 m, beam 180 at 1.968 m.
    assert r[0] == pytest.approx(2.032, abs=1e-6)
    assert r[180] == pytest.approx(1.968, abs=1e-6)
    assert r[90] == pytest.approx(2.0, abs=1e-6)  # counter-clockwise: beam 90 looks left (+y)


@pytest.mark.parametrize("no_return,value", [("inf", math.inf), ("zero", 0.0)])
def test_no_return_value(no_return, value):
    world = make_world(walls=[[1.0, -0.05, 1.0, 0.05]])
    sim = Simulator(world, noiseless(no_return=no_return))
    r = sim.scan()
    assert r[0] == pytest.approx(1.032, abs=1e-6)
    assert r[180] == value


def test_closer_than_range_min_is_no_return():
    world = make_world(walls=[[-0.2, -1.0, -0.2, 1.0]])  # 0.168 m behind base_scan
    sim = Simulator(world, noiseless(range_min=0.2))
    assert math.isinf(sim.scan()[180])


def test_range_noise_statistics(arena):
    sigma = 0.02
    sim = Simulator(arena, noiseless(noise_std=sigma), seed=3)
    errors = np.stack([sim.scan()[90] - 2.0 for _ in range(4000)])
    assert abs(errors.mean()) < 4 * sigma / math.sqrt(len(errors))
    assert errors.std() == pytest.approx(sigma, rel=0.05)


def test_same_seed_same_bits_different_seed_differs(maze):
    config = SimConfig(
        lidar=LidarConfig(noise_std=0.015, noise_rel=0.01), odom_noise=OdometryNoiseConfig(linear=0.05, angular=0.05)
    )

    def run(seed):
        sim = Simulator(maze, config, seed=seed)
        out = []
        for i in range(100):
            sim.step(0.15, 1.5 * math.sin(i / 7))
            out.append((sim.scan().copy(), sim.pose, sim.odom_pose))
        return out

    a, b, c = run(7), run(7), run(8)
    for (sa, pa, oa), (sb, pb, ob) in zip(a, b, strict=False):
        assert np.array_equal(sa, sb) and pa == pb and oa == ob
    assert not all(np.array_equal(sa, sc) for (sa, _, _), (sc, _, _) in zip(a, c, strict=False))


def test_odometry_noise_drifts_from_truth(arena):
    config = SimConfig(odom_noise=OdometryNoiseConfig(linear=0.05, angular=0.05))
    sim = Simulator(arena, config, seed=1)
    for i in range(300):
        sim.step(0.15, 0.8 if (i // 40) % 2 else -0.8)
    drift = math.hypot(sim.pose.x - sim.odom_pose.x, sim.pose.y - sim.odom_pose.y)
    assert drift > 0.01
    sim.reset()
    assert sim.odom_pose == Pose2D(0.0, 0.0, 0.0)


def _spread(config: SimConfig, wall_x: float, scans: int = 400) -> float:
    """The standard deviation of the beam straight at a wall `wall_x` metres from the LiDAR."""
    world = make_world(walls=[[wall_x - 0.032, -1.9, wall_x - 0.032, 1.9]], spawn=[0.0, 0.0, 0.0])
    sim = Simulator(world, config, seed=4)
    return float(np.std([sim.scan()[0] for _ in range(scans)]))


@pytest.mark.parametrize(
    ("profile", "near", "far"),
    [("gazebo", 0.01, 0.01), ("lds01", 0.005, 0.0175 * 1.5), ("stress", 0.015 + 0.01 * 0.3, 0.015 + 0.01 * 1.5)],
)
def test_noise_profiles_have_the_sigma_their_sources_give(profile, near, far):
    from tb_stage_sim.config import noise_profile

    config = noise_profile(profile)
    assert _spread(config, 0.3) == pytest.approx(near, rel=0.12)
    assert _spread(config, 1.5) == pytest.approx(far, rel=0.12)


def test_realistic_is_the_old_name_of_stress():
    from tb_stage_sim.config import noise_profile, noise_profiles

    assert {"none", "gazebo", "lds01", "stress", "realistic"} <= set(noise_profiles())
    assert noise_profile("realistic") == noise_profile("stress")


def test_an_lds02_scan_has_a_count_of_its_own_each_time_and_covers_the_circle(arena):
    config = noiseless(beams=245, beams_spread=15)
    sim = Simulator(arena, config)
    counts = []
    for _ in range(40):
        r = sim.scan()
        n = r.shape[0]
        counts.append(n)
        assert r[0] == pytest.approx(2.032, abs=1e-6)  # beam 0 looks forward whatever the count
        assert r[round(n / 4)] == pytest.approx(2.0 / math.cos(round(n / 4) * 2 * math.pi / n - math.pi / 2), abs=2e-3)
    assert min(counts) >= 230 and max(counts) <= 260 and len(set(counts)) > 10
    again = Simulator(arena, config)
    assert [again.scan().shape[0] for _ in range(40)] == counts  # the count comes from the seeded RNG


def test_a_spread_as_large_as_the_count_is_a_clear_error():
    with pytest.raises(ConfigError, match="lidar.beams_spread: expected < lidar.beams"):
        LidarConfig(beams=20, beams_spread=20)


def measure_numpy(lidar, x, y, th, world, rng):
    """The scan as numpy operations one by one: the reference of the compiled passes in lidar.py."""
    cfg = lidar.config
    c, s = math.cos(th), math.sin(th)
    dirx = np.multiply(lidar._cos, c)
    dirx -= s * lidar._sin
    diry = np.multiply(lidar._cos, s)
    diry += c * lidar._sin
    ranges = lidar.true_ranges(x, y, th, world)
    assert np.array_equal(lidar._dirx, dirx) and np.array_equal(lidar._diry, diry)
    hit = np.isfinite(ranges)
    measured = np.where(hit, ranges, 0.0)
    if cfg.noise_std > 0 or cfg.noise_rel > 0:
        if cfg.noise_split > 0:
            sigma = np.where(measured < cfg.noise_split, cfg.noise_std, cfg.noise_rel * measured)
        else:
            sigma = cfg.noise_std + cfg.noise_rel * measured
        measured += rng.standard_normal(cfg.beams) * sigma
    valid = hit & (measured >= cfg.range_min) & (measured <= cfg.range_max)
    return np.where(valid, measured, lidar.no_return_value).astype(np.float32)


@pytest.mark.parametrize(
    "lidar",
    [
        {},
        {"noise_std": 0.015, "noise_rel": 0.01},
        {"noise_std": 0.01, "noise_rel": 0.035, "noise_split": 0.5, "no_return": "zero"},
        {"noise_std": 0.3, "range_min": 0.5, "range_max": 2.5},
    ],
)
def test_compiled_scan_equals_numpy_operations_bit_for_bit(maze, lidar):
    sim = Simulator(maze, SimConfig(lidar=LidarConfig(**lidar)), seed=5)
    reference = np.random.default_rng(5)
    reference.bit_generator.state = sim.rng.bit_generator.state
    for i in range(60):
        sim.step(0.2, 2.0 * math.sin(i / 5))
        want = measure_numpy(sim.lidar, sim._x, sim._y, sim._th, sim.world, reference)
        got = sim.scan()
        assert got.dtype == np.float32
        assert np.array_equal(got, want) and np.array_equal(np.isinf(got), np.isinf(want))
