import os

import numpy as np
import pytest

from tb_dql_agent.replay import ReplayBuffer


def obs(v):
    return np.full(4, v, dtype=np.float32)


def test_observations_stored_once_and_next_obs_by_index():
    rb = ReplayBuffer(100, 4)
    for t in range(5):  # one episode of 5 steps: 6 observations
        rb.add(obs(t), t % 5, float(t), obs(t + 1), t == 4, continues=t > 0)
    rb.add(obs(10), 0, 0.0, obs(11), False, continues=False)  # a new episode starts a new slot
    assert rb.filled == 8 and len(rb) == 6
    o, a, r, n, d = rb.sample(6)
    np.testing.assert_array_equal(n[:, 0], np.where(o[:, 0] == 10, 11, o[:, 0] + 1))
    np.testing.assert_array_equal(r, np.where(o[:, 0] == 10, 0, o[:, 0]))
    assert set(d[o[:, 0] == 4]) <= {1.0}


def test_wraparound_never_samples_an_overwritten_pair():
    rb = ReplayBuffer(7, 4, seed=3)
    for t in range(50):
        rb.add(obs(t), 0, 0.0, obs(t + 1), False, continues=t % 9 != 0)
        if len(rb) >= 3:
            o, _, _, n, _ = rb.sample(3)
            np.testing.assert_array_equal(n[:, 0], o[:, 0] + 1)


def test_float16_and_errors():
    rb = ReplayBuffer(10, 4, dtype="float16")
    rb.add(obs(0.5), 1, 1.0, obs(0.25), False, False)
    assert rb.obs.dtype == np.float16 and rb.sample(1)[0].dtype == np.float32
    with pytest.raises(ValueError, match="only 1 stored"):
        rb.sample(2)
    with pytest.raises(ValueError, match="dtype"):
        ReplayBuffer(10, 4, dtype="float64")


def rss_bytes() -> int:
    with open(f"/proc/{os.getpid()}/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_a_million_transitions_fit_and_a_short_run_touches_little():
    before = rss_bytes()
    rb = ReplayBuffer(1_000_000, 364)
    assert rb.nbytes <= 1.6e9
    for t in range(2000):
        rb.add(np.ones(364, np.float32), 0, 0.0, np.ones(364, np.float32), False, continues=t > 0)
    assert rss_bytes() - before < 100e6  # pages are only mapped as they are written
    assert ReplayBuffer(1_000_000, 364, dtype="float16").nbytes < 0.8e9


def sample_numpy(rb, batch):
    """Replay sampling as numpy's indexing: the reference of the compiled passes."""
    picked = np.empty(0, dtype=np.int64)
    while picked.size < batch:
        cand = rb.rng.integers(0, rb.filled, size=2 * batch)
        picked = np.concatenate([picked, cand[rb.valid[cand]]])
    idx = picked[:batch]
    return rb.obs[idx], rb.action[idx], rb.reward[idx], rb.obs[rb.next_slot[idx]], rb.done[idx]


@pytest.mark.parametrize("into", [False, True])
def test_compiled_sampling_draws_and_copies_as_numpy_indexing(into):
    rb = ReplayBuffer(50, 6, seed=4)
    rng = np.random.default_rng(0)
    for t in range(130):  # wrapped around, with invalid slots between episodes
        rb.add(
            rng.standard_normal(6).astype(np.float32),
            t % 5,
            float(t),
            rng.standard_normal(6).astype(np.float32),
            t % 11 == 10,
            continues=t % 11 != 0,
        )
    out = tuple(
        np.empty((16, 6) if i in (0, 3) else 16, dt)
        for i, dt in enumerate([np.float32, np.int64, np.float32, np.float32, np.float32])
    )
    for _ in range(20):
        state = rb.rng.bit_generator.state
        want = sample_numpy(rb, 16)
        drawn = rb.rng.bit_generator.state
        rb.rng.bit_generator.state = state
        got = rb.sample(16, out if into else None)
        for g, w in zip(got, want, strict=True):
            assert g.dtype == w.dtype and np.array_equal(g, w)
        assert rb.rng.bit_generator.state == drawn  # the same draws, so a run's stream goes on as before


def huge_pages_offered() -> bool:
    try:
        with open("/sys/kernel/mm/transparent_hugepage/enabled") as f:
            return "[never]" not in f.read()
    except OSError:
        return False


@pytest.mark.skipif(not huge_pages_offered(), reason="the kernel offers no transparent huge pages")
def test_the_observations_lie_in_huge_pages():
    rb = ReplayBuffer(100_000, 364)
    for t in range(20_000):  # 29 MB of observations
        rb.add(np.ones(364, np.float32), 0, 0.0, np.ones(364, np.float32), False, continues=t > 0)
    start = rb.obs.__array_interface__["data"][0]
    huge_kb, inside = 0, False
    with open(f"/proc/{os.getpid()}/smaps") as f:
        for line in f:
            head = line.split()[0]
            if "-" in head and not head.endswith(":"):
                low, high = (int(v, 16) for v in head.split("-"))
                inside = low <= start < high
            elif inside and head == "AnonHugePages:":
                huge_kb = int(line.split()[1])
    assert huge_kb >= 16 * 1024, f"the observations' map holds {huge_kb} kB of huge pages"
