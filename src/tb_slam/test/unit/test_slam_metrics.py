import numpy as np
import pytest

from tb_common.se2 import compose_array
from tb_slam.metrics import ate, relations_error, score_map, visible_walls


def _box(h=12, w=14):
    g = np.zeros((h, w), dtype=np.int8)
    g[1, 1:-1] = g[-2, 1:-1] = g[1:-1, 1] = g[1:-1, -2] = 100
    g[5:7, 5:7] = 100  # a solid block: its inside cannot be seen
    return g


def test_perfect_and_shifted_maps():
    truth = _box()
    perfect = score_map(truth.copy(), truth, (3, 3))
    assert (perfect.precision, perfect.recall, perfect.f1, perfect.false_free, perfect.coverage) == (1, 1, 1, 0, 1)
    assert perfect.wall_gaps == 0
    shifted = np.roll(truth, 1, axis=1)
    assert score_map(shifted, truth, (3, 3), tolerance=1).f1 == 1.0
    assert score_map(shifted, truth, (3, 3), tolerance=0).f1 < 0.7


def test_missing_walls_count_as_false_free_and_unseen_cells_do_not():
    truth = _box()
    estimate = truth.copy()
    estimate[1, 3:8] = 0  # 5 wall cells seen as free
    estimate[-2, 3:8] = -1  # 5 wall cells never seen
    s = score_map(estimate, truth, (3, 3))
    walls = visible_walls(truth, (3, 3)).sum()
    assert np.isclose(s.false_free, 5 / walls)
    assert np.isclose(s.wall_gaps, 3 / walls)  # the two end cells of the hole have a wall next to them
    assert s.recall < 1.0 and s.precision == 1.0


def test_a_wall_drawn_one_cell_off_is_free_cell_by_cell_but_not_a_gap():
    truth = _box()
    estimate = truth.copy()
    estimate[1, 3:8] = 0
    estimate[2, 3:8] = 100  # the same stretch of wall, one cell inward
    s = score_map(estimate, truth, (3, 3))
    assert s.false_free > 0 and s.wall_gaps == 0 and s.f1 == 1.0


def test_inside_of_solids_is_not_a_visible_wall():
    walls = visible_walls(_box(), (3, 3))
    assert walls[5, 5] and walls[6, 6]  # 2x2 block: every cell borders free space
    g = _box()
    g[4:9, 4:9] = 100
    assert not visible_walls(g, (2, 2))[6, 6]


def test_ate_and_relations():
    truth = np.array([[0, 0, 0], [1, 0, 0], [1, 1, np.pi / 2]], dtype=float)
    assert ate(truth, truth) == 0.0
    assert np.isclose(ate(truth + np.array([0.1, 0, 0]), truth), 0.1)
    times = np.array([10.0, 11.0, 12.0])
    rel = np.array([[10.0, 11.0, 1.0, 0.0, 0.0], [11.0, 12.0, 0.0, 1.0, np.pi / 2]])
    zero = relations_error(times, truth, rel)
    assert zero.count == 2 and zero.translation_mean < 1e-12 and zero.rotation_mean < 1e-12
    # a trajectory that is 10 % too long in its first step
    stretched = truth.copy()
    stretched[1:, 0] += 0.1
    err = relations_error(times, stretched, rel)
    assert np.isclose(err.translation_mean, 0.05) and err.rotation_mean < 1e-12
    # the metric does not depend on the frame the trajectory is given in
    moved = compose_array(np.array([5.0, -3.0, 1.0]), stretched)
    assert np.isclose(relations_error(times, moved, rel).translation_mean, 0.05)
    with pytest.raises(ValueError, match="no pose within"):
        relations_error(times, truth, np.array([[10.0, 13.5, 1.0, 0.0, 0.0]]))
