import numpy as np

from tb_slam.resampling import entropy, neff, normalized, slot_assignment, systematic


def test_weights_follow_gmapping_normalisation():
    w = normalized(np.array([0.0, -30.0, -60.0]), ogain=3.0)
    assert np.isclose(w.sum(), 1.0)
    # exp(-30 / (3 * 3)) between neighbours
    assert np.isclose(w[1] / w[0], np.exp(-30 / 9)) and np.isclose(w[2] / w[1], np.exp(-30 / 9))
    assert np.isclose(neff(np.full(4, 0.25)), 4.0) and np.isclose(neff(np.array([1.0, 0, 0, 0])), 1.0)
    assert np.isclose(entropy(np.full(4, 0.25)), np.log(4))


def test_systematic_resampling_copies_in_proportion_to_weight():
    rng = np.random.default_rng(0)
    weights = np.array([0.5, 0.25, 0.125, 0.125, 0.0, 0.0, 0.0, 0.0])
    for _ in range(50):
        counts = np.bincount(systematic(weights, rng), minlength=8)
        # low variance: each count is the floor or the ceiling of N w
        assert np.all(np.abs(counts - 8 * weights) < 1.0 + 1e-9)
        assert counts[4:].sum() == 0


def test_survivors_keep_their_slot_and_only_dropped_slots_are_overwritten():
    indexes = np.array([0, 0, 0, 2, 3, 3])
    parent, copies = slot_assignment(indexes)
    assert sorted(parent.tolist()) == sorted(indexes.tolist())
    assert parent[0] == 0 and parent[2] == 2 and parent[3] == 3
    assert sorted(dst for _, dst in copies) == [1, 4, 5]
    assert all(parent[dst] == src for src, dst in copies)
