import numpy as np

from tb_common.se2 import compose_array, inverse_array, relative_array
from tb_slam.motion import MotionModel


def test_pose_algebra_round_trips():
    a, b = np.array([1.0, -2.0, 2.5]), np.array([0.3, 0.4, -3.0])
    np.testing.assert_allclose(compose_array(a, relative_array(a, b)), b, atol=1e-12)
    np.testing.assert_allclose(compose_array(a, inverse_array(a)), np.zeros(3), atol=1e-12)


def test_motion_model_moves_every_particle_by_the_odometry_increment():
    rng = np.random.default_rng(1)
    old, new = np.array([1.0, 1.0, 0.5]), np.array([1.2, 1.1, 0.7])
    start = np.tile([[3.0, -1.0, -1.0]], (4000, 1))
    exact = MotionModel(0, 0, 0, 0).sample(start, new, old, rng)
    np.testing.assert_allclose(exact, compose_array(start, relative_array(old, new)), atol=1e-12)
    noisy = MotionModel(0.1, 0.2, 0.1, 0.2).sample(start, new, old, rng)
    d = relative_array(old, new)
    spread = relative_array(compose_array(start, d), noisy).std(axis=0)
    # GMapping: sigma_x = srr |dx| + str |dth| + 0.3 srr |dy|, sigma_th = stt |dth| + srt |d|
    expected_x = 0.1 * abs(d[0]) + 0.1 * abs(d[2]) + 0.03 * abs(d[1])
    expected_th = 0.2 * abs(d[2]) + 0.2 * np.hypot(d[0], d[1])
    assert abs(spread[2] - expected_th) < 0.1 * expected_th
    assert abs(noisy[:, 2].std() - expected_th) < 0.1 * expected_th
    assert spread[0] > 0.5 * expected_x
