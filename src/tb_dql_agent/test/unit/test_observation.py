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
