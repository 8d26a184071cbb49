import math

import numpy as np
import pytest

from tb_dql_agent.observation import ObservationError, build_state, heading_to, sanitize_ranges


def test_sanitize_no_returns_to_range_max():
    r = np.array([0.0, np.inf, np.nan, -1.0, 5.0, 1.25], dtype=np.float32)
    np.testing.assert_array_equal(sanitize_ranges(r, 3.5, 6), [3.5, 3.5, 3.5, 3.5, 3.5, 1.25])


def test_wrong_beam_count_names_expected_and_got():
    with pytest.raises(ObservationError, match="/scan: expected 360 ranges, got 359"):
        sanitize_ranges(np.ones(359), 3.5, 360)


def test_heading_sign_convention():
    # Paper §3.1: 0 facing the point, ±π facing away, increasing as the robot turns clockwise toward it.
    assert heading_to(0, 0, 0.0, 1, 0) == pytest.approx(0.0)
    assert abs(heading_to(0, 0, 0.0, -1, 0)) == pytest.approx(math.pi)
    left = heading_to(0, 0, 0.0, 0, 1)
    assert left == pytest.approx(math.pi / 2)
    assert heading_to(0, 0, -0.1, 0, 1) > left  # turned clockwise: heading grew


def test_state_layout_and_scaling():
    ranges = np.full(360, 3.5, dtype=np.float32)
    ranges[90] = 0.7  # closest obstacle on the left
    angles = 2 * math.pi / 360 * np.arange(360)
    out = np.zeros(364, dtype=np.float32)
    build_state(ranges, angles, (0.0, 0.0, 0.0), (1.75, 0.0), 3.5, out)
    assert out[:360].max() == pytest.approx(1.0) and out[90] == pytest.approx(0.2)
    assert out[360] == pytest.approx(0.0)  # heading to goal / π
    assert out[361] == pytest.approx(0.5)  # distance to goal / range_max
    assert out[362] == pytest.approx(0.2)  # closest obstacle / range_max
    assert out[363] == pytest.approx(0.5)  # heading to it: +π/2, in radians / π (not a beam index)


def sanitize_numpy(ranges, range_max):
    r = np.asarray(ranges, dtype=np.float32)
    bad = ~np.isfinite(r) | (r <= 0.0) | (r > range_max)
    return np.where(bad, np.float32(range_max), r)


def state_numpy(ranges, range_max, scaled):
    """The ranges part of the state and the closest beam, as numpy's operations one by one."""
    out = np.zeros(ranges.shape[0], dtype=np.float32)
    out[:] = ranges
    if scaled:
        out *= 1.0 / range_max
    return out, int(np.argmin(ranges))


@pytest.mark.parametrize("range_max", [3.5, 12.0, 3.3])
@pytest.mark.parametrize("scaled", [True, False])
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_compiled_state_equals_numpy_operations_bit_for_bit(range_max, scaled, dtype):
    rng = np.random.default_rng(2)
    angles = 2 * math.pi / 360 * np.arange(360)
    for trial in range(50):
        raw = rng.uniform(-0.5, range_max + 1.0, 360).astype(dtype)
        raw[rng.integers(0, 360, 20)] = rng.choice([0.0, np.inf, -np.inf, np.nan], 20)
        if trial % 10 == 0:
            raw[:] = range_max  # all equal: the first beam is the closest
        clean = sanitize_ranges(raw, range_max, 360)
        assert clean.dtype == np.float32 and np.array_equal(clean, sanitize_numpy(raw, range_max))
        ranges = raw if trial % 2 else clean  # the state of raw ranges too (NaN: the first NaN is the closest)
        out = np.zeros(364, dtype=np.float32)
        build_state(ranges, angles, (0.1, -0.2, 0.3), (1.0, 1.0), range_max, out, scaled)
        want, k = state_numpy(ranges, range_max, scaled)
        assert np.array_equal(out[:360], want, equal_nan=True)
        expected = float(ranges[k]) / range_max if scaled else float(ranges[k])
        assert np.array_equal(out[362], np.float32(expected), equal_nan=True)
