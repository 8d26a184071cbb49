"""Property-based: random, truncated and mutated training configs, checkpoints and bags, and any scan, give one
clear error or a sound result, never another exception or a silently wrong value."""

import math

import numpy as np
import yaml
from bringup_helpers import episode_rows, small_config
from hypothesis import given
from hypothesis import strategies as st

from tb_bringup.bags import BagError, read_episodes, write_episodes
from tb_common.config import ConfigError
from tb_dql_agent.checkpoint import CheckpointError, load_checkpoint
from tb_dql_agent.config import TrainConfig, default_config_path, load_config
from tb_dql_agent.metrics import FIELDS
from tb_dql_agent.observation import ObservationError, sanitize_ranges
from tb_dql_agent.trainer import train

values = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True, allow_subnormal=False) | st.integers() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner, max_size=3),
    max_leaves=6,
)
DEFAULTS = yaml.safe_load(default_config_path().read_text())
KEYS = [(section, key) for section, fields in DEFAULTS.items() for key in fields]


def check_config(path=None, overrides=None) -> None:
    try:
        config = load_config(path, overrides)
    except ConfigError as exc:
        assert str(path or "defaults") in str(exc)
        return
    assert isinstance(config, TrainConfig)
    assert config.run.episodes > 0 and config.learner.batch_size <= config.learner.replay_capacity


@given(st.sampled_from(KEYS), values)
def test_a_config_field_set_to_anything(section_key, value):
    section, key = section_key
    check_config(default_config_path(), {section: {key: value}})


@given(st.data())
def test_a_truncated_config_file(tmp_path_factory, data):
    text = default_config_path().read_bytes()
    path = tmp_path_factory.mktemp("c") / "train.yaml"
    path.write_bytes(text[: data.draw(st.integers(0, len(text)))])
    check_config(path)


@given(st.binary(max_size=300))
def test_random_bytes_as_a_config(tmp_path_factory, blob):
    path = tmp_path_factory.mktemp("c") / "train.yaml"
    path.write_bytes(blob)
    check_config(path)


CHECKPOINT: dict = {}


def a_checkpoint(tmp_path_factory) -> bytes:
    """One real checkpoint from a short training run (built once)."""
    if "bytes" not in CHECKPOINT:
        from tb_bringup.train import build
        from tb_stage_sim.config import SimConfig

        out = tmp_path_factory.mktemp("ckpt")
        train(build(small_config(run={"episodes": 1}, task={"max_steps": 20}), SimConfig()), out)
        CHECKPOINT["bytes"] = (out / "checkpoint.pt").read_bytes()
    return CHECKPOINT["bytes"]


@given(st.data())
def test_a_damaged_checkpoint_is_one_checkpoint_error(tmp_path_factory, data):
    blob = a_checkpoint(tmp_path_factory)
    how = data.draw(st.sampled_from(["truncate", "prefix", "random", "flip"]))
    if how == "flip":  # one byte anywhere: torch's zip reader alone would load most of these
        at = data.draw(st.integers(0, len(blob) - 1))
        damaged = blob[:at] + bytes([blob[at] ^ data.draw(st.integers(1, 255))]) + blob[at + 1 :]
    elif how == "truncate":
        damaged = blob[: data.draw(st.integers(0, len(blob) - 1))]
    elif how == "prefix":
        damaged = data.draw(st.binary(min_size=1, max_size=64)) + blob
    else:
        damaged = data.draw(st.binary(max_size=2000))
    path = tmp_path_factory.mktemp("c") / "checkpoint.pt"
    path.write_bytes(damaged)
    try:
        state = load_checkpoint(path)
    except CheckpointError as exc:
        assert str(path) in str(exc)
    else:
        # only a flip in bytes torch ignores (zip metadata) may load, and then with every value as saved
        assert how == "flip", f"a {how} checkpoint loaded"
        original = tmp_path_factory.mktemp("c") / "original.pt"
        original.write_bytes(blob)
        assert state["digest"] == load_checkpoint(original)["digest"]


BAG: dict = {}


@given(st.data())
def test_a_cut_bag_gives_the_episodes_before_the_cut(tmp_path_factory, data):
    rows = episode_rows(30)
    if "bytes" not in BAG:
        BAG["bytes"] = write_episodes(tmp_path_factory.mktemp("b") / "run.bag", rows).read_bytes()
    blob = BAG["bytes"]
    path = tmp_path_factory.mktemp("b") / "cut.bag"
    cut = data.draw(st.integers(0, len(blob)))
    path.write_bytes(blob[:cut])
    try:
        got, report = read_episodes(path, FIELDS)
    except BagError as exc:
        assert str(path) in str(exc)
        return
    assert got == rows[: len(got)], "episodes read from a cut bag must be the recorded ones"
    assert (cut == len(blob)) == (got == rows and not report.warnings)


@given(st.binary(max_size=600))
def test_random_bytes_as_a_bag(tmp_path_factory, blob):
    path = tmp_path_factory.mktemp("b") / "random.bag"
    path.write_bytes(blob)
    try:
        got, _ = read_episodes(path, FIELDS)
    except BagError as exc:
        assert str(path) in str(exc)
        return
    assert got == []


@given(
    st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32, allow_subnormal=False), max_size=30),
    st.floats(0.1, 10.0, allow_subnormal=False),
)
def test_any_scan_ranges_become_an_observation_or_a_scan_error(ranges, range_max):
    try:
        r = sanitize_ranges(np.array(ranges, dtype=np.float32), range_max, 24)
    except ObservationError as exc:
        assert "expected 24 ranges" in str(exc)
        return
    assert r.shape == (24,) and np.all(np.isfinite(r)) and np.all((r > 0) & (r <= np.float32(range_max)))
    assert all(math.isfinite(v) for v in r)
