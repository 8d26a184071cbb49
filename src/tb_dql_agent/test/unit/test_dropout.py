import numpy as np
import pytest
import torch

from tb_dql_agent.dropout import MaskGenerator, dropout_masks


def torch_masks(generator: torch.Generator, shape, keep: float) -> np.ndarray:
    """torch's CPU dropout draw (bernoulli_(keep) on the activations' shape), inverted: the reference."""
    mask = torch.empty(shape).bernoulli_(keep, generator=generator).numpy()
    mask /= np.float32(keep)
    return mask


@pytest.mark.parametrize("keep", [0.8, 0.5, 0.1234567])
@pytest.mark.parametrize("seed", [0, 7, 2**40 + 3])
def test_masks_equal_torchs_bernoulli_bit_for_bit_across_regenerations(seed, keep):
    reference = torch.Generator().manual_seed(seed)
    ours = MaskGenerator(reference.get_state())
    for shape in [(64, 64), (1, 64), (3, 5), (64, 64), (311, 7), (64, 64)]:  # 2 words an element: many twists
        want = torch_masks(reference, shape, keep)
        got = np.empty(shape, dtype=np.float32)
        ours.fill(got, keep)
        assert np.array_equal(got, want)
    assert torch.equal(ours.get_state(), reference.get_state())  # and the states stand alike afterwards


def test_state_round_trips_through_torch_and_resumes_the_stream():
    torch.manual_seed(11)
    ours = MaskGenerator()  # starts where torch's global generator stands
    assert torch.equal(ours.get_state(), torch.get_rng_state())
    ours.fill(np.empty((64, 64), np.float32), 0.8)
    saved = ours.get_state()
    a = np.empty((64, 64), np.float32)
    ours.fill(a, 0.8)
    resumed = MaskGenerator(saved)
    b = np.empty((64, 64), np.float32)
    resumed.fill(b, 0.8)
    assert np.array_equal(a, b)
    reference = torch.Generator()
    reference.set_state(saved)  # torch takes the state back
    assert np.array_equal(torch_masks(reference, (64, 64), 0.8), a)


def test_population_members_draw_from_their_own_streams():
    generators = [MaskGenerator(torch.Generator().manual_seed(s).get_state()) for s in (1, 2, 1)]
    out = dropout_masks(generators, np.empty((3, 64, 64), np.float32), 0.8)
    assert np.array_equal(out[0], out[2]) and not np.array_equal(out[0], out[1])
    assert set(np.unique(out)) == {np.float32(0.0), np.float32(1.0) / np.float32(0.8)}


def test_bad_states_and_arrays_are_refused():
    with pytest.raises(ValueError, match="expected 5056 bytes"):
        MaskGenerator(torch.zeros(10, dtype=torch.uint8))
    with pytest.raises(ValueError, match="not a seeded mt19937"):
        MaskGenerator(torch.zeros(5056, dtype=torch.uint8))
    with pytest.raises(ValueError, match="contiguous float32"):
        MaskGenerator().fill(np.empty((4, 4)), 0.8)
    with pytest.raises(ValueError, match="2 generators for 3 members"):
        dropout_masks([MaskGenerator(), MaskGenerator()], np.empty((3, 2, 2), np.float32), 0.8)
