import numpy as np
import pytest

from tb_slam import kernels
from tb_slam.grid import FREE, OCCUPIED, UNKNOWN, GridSpec, binary, cells_from_grid, resample, ternary

SPEC = GridSpec.from_bounds(0.0, 0.0, 1.0, 1.0, 0.1)


def _register(cells, ranges, angles, pose=(0.05, 0.55, 0.0), max_urange=3.0, free_margin=0.0):
    r = np.asarray(ranges, dtype=np.float64)
    a = np.asarray(angles, dtype=np.float64)
    kernels.register_scan(cells, 0.0, 0.0, 0.1, *pose, r, np.cos(a), np.sin(a), max_urange, free_margin)


def test_a_beam_clears_the_cells_it_crosses_and_hits_its_endpoint():
    cells = SPEC.empty_cells()
    _register(cells, [0.62], [0.0])  # from x 0.05 to 0.67 along row 5
    row = cells[5]
    assert row[:6, 0].tolist() == [1, 1, 1, 1, 1, 1] and row[:6, 1].sum() == 0
    assert row[6, 0] == 1 and row[6, 1] == 1
    assert np.isclose(row[6, 2], 0.67 - 0.65) and np.isclose(row[6, 3], 0.0)  # hit point offset from the centre
    assert row[7:, 0].sum() == 0
    grid = ternary(cells)
    assert grid[5, 6] == OCCUPIED and (grid[5, :6] == FREE).all() and grid[0, 0] == UNKNOWN


def test_free_margin_spares_the_cells_next_to_a_return_but_not_a_max_range_beam():
    cells = SPEC.empty_cells()
    # Endpoint 0.67 in cell 6; cell 5's centre (0.55) is 0.12 m from it, cell 4's 0.22 m.
    _register(cells, [0.62], [0.0], free_margin=0.15)
    assert cells[5, :6, 0].tolist() == [1, 1, 1, 1, 1, 0]  # the face-adjacent cell is not cleared
    assert cells[5, 6, 0] == 1 and cells[5, 6, 1] == 1  # the hit itself is unchanged
    cut = SPEC.empty_cells()
    _register(cut, [0.9], [0.0], max_urange=0.5, free_margin=0.15)  # no return: clears up to the cut
    assert cut[5, :5, 0].tolist() == [1, 1, 1, 1, 1]


def test_beams_at_max_urange_only_clear_and_skipped_beams_do_nothing():
    cells = SPEC.empty_cells()
    _register(cells, [0.9, 0.0], [0.0, np.pi / 2], max_urange=0.5)
    assert cells[..., 1].sum() == 0  # the 0.9 m beam is cut at 0.5 m: no wall
    assert cells[5, :5, 0].tolist() == [1, 1, 1, 1, 1] and cells[5, 5:, 0].sum() == 0
    assert cells[6:, :, 0].sum() == 0  # the 0.0 (no return) beam registered nothing


def test_hits_and_visits_decide_occupancy_with_the_threshold():
    cells = SPEC.empty_cells()
    cells[2, 2, 0], cells[2, 2, 1] = 10, 2  # 20 % of sightings ended here
    assert ternary(cells, occ_thresh=0.25)[2, 2] == FREE
    assert ternary(cells, occ_thresh=0.1)[2, 2] == OCCUPIED


def test_binary_grid_and_its_unknown_policy():
    grid = np.array([[-1, 0, 100], [65, 64, 30]], dtype=np.int8)
    assert binary(grid, "free").tolist() == [[0, 0, 1], [1, 0, 0]]
    assert binary(grid, "occupied").tolist() == [[1, 0, 1], [1, 0, 0]]
    with pytest.raises(ValueError, match="unknown-cell policy"):
        binary(grid, "maybe")


def test_saved_maps_become_matchable_cells():
    grid = np.array([[-1, 0, 100]], dtype=np.int8)
    cells = cells_from_grid(grid)
    assert cells[0, :, 0].tolist() == [0, 1, 1] and cells[0, :, 1].tolist() == [0, 0, 1]
    assert ternary(cells).tolist() == grid.tolist()


def test_resample_onto_a_shifted_grid():
    grid = np.arange(12, dtype=np.int8).reshape(3, 4)
    spec = GridSpec(0.0, 0.0, 0.1, 4, 3)
    onto = GridSpec(0.1, -0.1, 0.1, 4, 3)
    out = resample(grid, spec, onto)
    assert out[1:, :3].tolist() == grid[:2, 1:].tolist()
    assert (out[0] == UNKNOWN).all() and (out[:, 3] == UNKNOWN).all()
