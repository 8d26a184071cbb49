import math

import numpy as np
import pytest

from tb_slam.scan import LaserScanError, beam_angles, prepare


def test_both_no_return_forms_and_nan_are_skipped():
    ranges = [1.0, 0.0, math.inf, math.nan, 0.05, 3.6, 2.0]
    b = prepare(ranges, 0.0, 2 * math.pi / 7, 0.12, 3.49)
    assert b.ranges.tolist() == [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0]
    assert b.valid == 2
    zero_form = prepare([1.0, 0.0, 2.0], 0.0, 0.1, 0.12, 3.49)
    inf_form = prepare([1.0, math.inf, 2.0], 0.0, 0.1, 0.12, 3.49)
    np.testing.assert_array_equal(zero_form.ranges, inf_form.ranges)


@pytest.mark.parametrize(
    ("count", "angle_min", "inc"),
    [(360, 0.0, 2 * math.pi / 360), (359, 0.0, 2 * math.pi / 358), (720, -math.pi, 2 * math.pi / 720), (5, 1.0, -0.1)],
)
def test_angles_are_computed_never_assumed(count, angle_min, inc):
    b = prepare(np.ones(count), angle_min, inc, 0.12, 3.49)
    expected = angle_min + np.arange(count) * inc
    np.testing.assert_allclose(np.arctan2(b.sin, b.cos), np.arctan2(np.sin(expected), np.cos(expected)))
    np.testing.assert_allclose(beam_angles(count, angle_min, inc), expected)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"ranges": []}, "ranges"),
        ({"angle_increment": 0.0}, "angle_increment"),
        ({"angle_min": math.nan}, "angle_min"),
        ({"max_range": 0.0}, "range_max"),
    ],
)
def test_unusable_scans_name_the_field(kwargs, field):
    args = {"ranges": [1.0, 2.0], "angle_min": 0.0, "angle_increment": 0.1, "range_min": 0.12, "max_range": 3.49}
    args.update(kwargs)
    with pytest.raises(LaserScanError, match=field):
        prepare(**args)
