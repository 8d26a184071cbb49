import math

import numpy as np
import pytest

from tb_stage_sim.raycast import cast_rays, cast_rays_numpy

N = 360
INC = 2 * math.pi / N


def scan(ox, oy, yaw, segs, circles=None, max_range=3.5, n=N):
    segs = np.asarray(segs, dtype=float).reshape(-1, 4)
    circles = np.zeros((0, 3)) if circles is None else np.asarray(circles, dtype=float).reshape(-1, 3)
    inc = 2 * math.pi / n
    angles = yaw + inc * np.arange(n)
    out = np.empty(n)
    cast_rays(ox, oy, yaw, inc, np.cos(angles), np.sin(angles), max_range, segs, circles, out)
    return out


SQUARE = [[-2, -2, 2, -2], [2, -2, 2, 2], [2, 2, -2, 2], [-2, 2, -2, -2]]


def test_square_room_analytic():
    r = scan(0.0, 0.0, 0.0, SQUARE)
    expected = [2.0 / max(abs(math.cos(a)), abs(math.sin(a))) for a in INC * np.arange(N)]
    expected = np.where(np.array(expected) <= 3.5, expected, np.inf)
    np.testing.assert_allclose(r, expected, rtol=0, atol=1e-12)


def test_beam_through_a_corner():
    r = scan(0.0, 0.0, 0.0, SQUARE, max_range=5.0)
    assert r[45] == pytest.approx(2 * math.sqrt(2), abs=1e-12)
    assert r[135] == pytest.approx(2 * math.sqrt(2), abs=1e-12)


def test_beam_parallel_to_a_wall():
    # Collinear: the beam runs along the wall's line and meets its end.
    assert scan(0.0, 0.0, 0.0, [[1.0, 0.0, 2.0, 0.0]])[0] == pytest.approx(1.0, abs=1e-12)
    # Parallel but offset: no hit on that beam, hits on the beams that see the wall.
    r = scan(0.0, 0.0, 0.0, [[1.0, 0.5, 2.0, 0.5]])
    assert math.isinf(r[0])
    assert r[20] == pytest.approx(0.5 / math.sin(20 * INC), abs=1e-12)
    # Scanner standing on the wall: zero range along it.
    assert scan(1.5, 0.0, 0.0, [[1.0, 0.0, 2.0, 0.0]])[0] == 0.0


def test_grazing_and_inside_circle():
    r = scan(0.0, 0.0, 0.0, [], circles=[[2.0, 1.0, 1.0]])
    assert r[0] == pytest.approx(2.0, abs=1e-7)  # tangent at (2, 0)
    assert r[int(round(math.atan2(1, 2) / INC))] < 2.0
    assert math.isinf(r[300])
    inside = scan(0.0, 0.0, 0.0, [], circles=[[0.5, 0.0, 1.0]])
    assert inside[0] == pytest.approx(1.5, abs=1e-12) and inside[180] == pytest.approx(0.5, abs=1e-12)


def test_max_range_cutoff():
    r = scan(0.0, 0.0, 0.0, [[3.6, -1, 3.6, 1]])
    assert np.isinf(r).all()
    r = scan(0.0, 0.0, 0.0, [[3.4, -1, 3.4, 1]])
    assert r[0] == pytest.approx(3.4)


@pytest.mark.parametrize("seed", range(20))
def test_kernel_matches_numpy_reference(seed):
    rng = np.random.default_rng(seed)
    segs = rng.uniform(-3, 3, size=(rng.integers(1, 40), 4))
    circles = np.column_stack([rng.uniform(-3, 3, size=(5, 2)), rng.uniform(0.05, 0.5, size=5)])
    ox, oy = rng.uniform(-1, 1, size=2)
    yaw = rng.uniform(-math.pi, math.pi)
    n = int(rng.choice([360, 24, 1000]))
    fast = scan(ox, oy, yaw, segs, circles, n=n)
    ref = cast_rays_numpy(ox, oy, yaw + 2 * math.pi / n * np.arange(n), 3.5, segs, circles)
    np.testing.assert_array_equal(np.isfinite(fast), np.isfinite(ref))
    ok = np.isfinite(ref)
    np.testing.assert_allclose(fast[ok], ref[ok], rtol=0, atol=1e-9)
