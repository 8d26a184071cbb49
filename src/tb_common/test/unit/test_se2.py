import math

import numpy as np
import pytest

from tb_common import se2


def test_wrap_angle_is_half_open_at_pi():
    assert se2.wrap_angle(math.pi) == -math.pi
    assert se2.wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert se2.wrap_angle(-math.pi) == -math.pi


def test_compose_inverse_relative():
    a, b = (1.0, 2.0, 0.5), (-0.3, 0.7, 2.9)
    assert se2.compose(se2.inverse(a), a) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)
    assert se2.compose(a, se2.relative(a, b)) == pytest.approx(b, abs=1e-12)
    # a quarter turn: x of b becomes y
    assert se2.compose((0.0, 0.0, math.pi / 2), (1.0, 0.0, 0.0)) == pytest.approx((0.0, 1.0, math.pi / 2))


def test_array_form_equals_the_scalar_form():
    rng = np.random.default_rng(0)
    a = rng.uniform(-3, 3, (50, 3))
    b = rng.uniform(-3, 3, (50, 3))
    batched = se2.compose_array(a, b)
    for i in range(50):
        assert batched[i] == pytest.approx(se2.compose(tuple(a[i]), tuple(b[i])), abs=1e-12)
    assert se2.relative_array(a, b)[7] == pytest.approx(se2.relative(tuple(a[7]), tuple(b[7])), abs=1e-12)


class Q:
    def __init__(self, x, y, z, w):
        self.x, self.y, self.z, self.w = x, y, z, w


@pytest.mark.parametrize("yaw", [0.0, 0.3, -2.0, math.pi - 1e-9])
def test_yaw_round_trip_and_non_unit_quaternions(yaw):
    q = se2.quaternion_from_yaw(yaw)
    assert se2.yaw_from_quaternion(Q(*q)) == pytest.approx(yaw, abs=1e-12)
    assert se2.yaw_from_quaternion(Q(*(2.5 * c for c in q))) == pytest.approx(yaw, abs=1e-12)
