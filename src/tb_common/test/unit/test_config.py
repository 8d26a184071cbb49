from dataclasses import dataclass, field

import pytest

from tb_common.config import ConfigError, constraint, from_dict, load, merge, positive


@dataclass(frozen=True)
class Inner:
    rate: float = field(default=1.0, metadata=constraint(positive, "> 0 (Hz)"))
    name: str = "x"


@dataclass(frozen=True)
class Outer:
    count: int = 3
    inner: Inner = field(default_factory=Inner)

    def __post_init__(self) -> None:
        if self.count > 10 and self.inner.rate < 1.0:
            raise ConfigError("count > 10 needs inner.rate >= 1")


def test_partial_mappings_fill_defaults_and_coerce_ints_to_floats():
    c = from_dict(Outer, {"inner": {"rate": 2}})
    assert c == Outer(3, Inner(2.0, "x")) and isinstance(c.inner.rate, float)


@pytest.mark.parametrize(
    ("data", "words"),
    [
        ({"cont": 1}, ["f.yaml", "unknown field(s) ['cont']", "allowed"]),
        ({"inner": {"rate": -1}}, ["f.yaml", "'inner.rate'", "> 0 (Hz)", "-1"]),
        ({"count": 1.5}, ["'count'", "an integer", "1.5"]),
        ({"count": True}, ["'count'", "an integer"]),
        ({"inner": {"rate": float("nan")}}, ["'inner.rate'", "finite"]),
        ({"inner": 3}, ["'inner'", "a mapping"]),
        ({"count": 11, "inner": {"rate": 0.5}}, ["f.yaml: count > 10"]),  # a cross-field check names the source too
    ],
)
def test_bad_values_name_the_source_field_expected_and_got(data, words):
    with pytest.raises(ConfigError) as err:
        from_dict(Outer, data, source="f.yaml")
    for w in words:
        assert w in str(err.value)


def test_load_merges_overrides_by_section_and_names_bad_files(tmp_path):
    path = tmp_path / "c.yaml"
    path.write_text("count: 4\ninner:\n  rate: 3.0\n  name: y\n")
    assert load(Outer, path, {"inner": {"rate": 5}}) == Outer(4, Inner(5.0, "y"))
    assert merge({"a": {"b": 1, "c": 2}}, {"a": {"c": 3}}) == {"a": {"b": 1, "c": 3}}
    path.write_bytes(b"\xff\xfe")
    with pytest.raises(ConfigError, match="not a text file"):
        load(Outer, path)
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ConfigError, match="expected a mapping"):
        load(Outer, path)
    with pytest.raises(ConfigError, match="cannot read"):
        load(Outer, tmp_path / "missing.yaml")
