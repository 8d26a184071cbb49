"""Any beam layout onto the state's 360 beams."""

import math

import numpy as np
import pytest

from tb_dql_agent.beams import BeamResampler, LayoutError

STEP = 2 * math.pi / 360


def test_the_lds01_layout_passes_through_unchanged():
    r = np.random.default_rng(0).uniform(0.1, 3.5, 360).astype(np.float32)
    r[[3, 7]] = (0.0, np.inf)  # no-returns stay what they were: sanitizing is the task's
    out = BeamResampler(360)(r, 0.0, np.float32(STEP))  # the message's float32 increment
    assert out is r or np.array_equal(out, r, equal_nan=True)


def test_an_lds02_scan_takes_each_state_beam_from_the_beams_at_its_angle():
    n = 237
    angles = 2 * math.pi / n * np.arange(n)
    r = (1.0 + angles).astype(np.float32)  # range grows with angle: each value says where it came from
    r[100] = 0.2  # one close return
    out = BeamResampler(360)(r, 0.0, 2 * math.pi / n)
    assert out.shape == (360,) and np.all(np.isfinite(out))
    k = np.arange(360)
    mid = np.abs(out - (1.0 + k * STEP)) < 2 * math.pi / n + 1e-6  # within one source beam of the state angle
    assert np.count_nonzero(~mid) == 1
    assert out[int(np.rint(angles[100] / STEP))] == np.float32(0.2)  # the close return is kept, not averaged away


def test_more_beams_than_the_state_keep_the_closest_of_each_state_beam():
    r = np.full(720, 2.0, dtype=np.float32)
    r[201] = 0.15
    out = BeamResampler(360)(r, 0.0, math.pi / 360)
    assert out.min() == np.float32(0.15) and np.count_nonzero(out == np.float32(0.15)) == 1
    assert out[100] == np.float32(0.15)  # 201 half-degrees is 100.5 degrees: rounded to state beam 100


def test_no_return_beams_do_not_win_and_an_uncovered_arc_has_no_return():
    r = np.full(180, 1.0, dtype=np.float32)
    r[10] = 0.0
    out = BeamResampler(360)(r, -math.pi / 2, math.pi / 180)  # the front half only, -90 to +89 degrees
    assert out[0] == 1.0 and out[45] == 1.0 and out[300] == 1.0
    assert np.isinf(out[180])  # straight behind: no beam there
    assert np.isinf(out[280])  # beam 10 alone saw nothing there


def test_a_layout_that_places_nothing_is_an_error_naming_the_field():
    with pytest.raises(LayoutError, match="/scan: angle_min 0.0, angle_increment 0.0"):
        BeamResampler(360)(np.ones(200), 0.0, 0.0)
    with pytest.raises(LayoutError, match="ranges: expected a non-empty list"):
        BeamResampler(360)(np.ones(0), 0.0, 0.01)
