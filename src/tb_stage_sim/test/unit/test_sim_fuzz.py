"""Property-based: random, truncated and mutated worlds, commands and quaternions give one clear error or a sound
result, never another exception or a silently wrong value."""

import math
from pathlib import Path

import yaml
from hypothesis import given
from hypothesis import strategies as st

from tb_common.se2 import quaternion_from_yaw, yaw_from_quaternion
from tb_stage_sim.errors import WorldError
from tb_stage_sim.kinematics import check_command
from tb_stage_sim.world import load_world, resolve_world

SHIPPED = {name: resolve_world(name).read_bytes() for name in ("arena_4x4", "maze_physical")}
FIELDS = ["name", "bounds", "walls", "spawn", "goals", "circles", "solids", "description"]
values = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True, allow_subnormal=False) | st.integers() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=5) | st.dictionaries(st.text(max_size=8), inner, max_size=4),
    max_leaves=12,
)


def check_world(path: Path) -> None:
    """A world that loads is sound: finite bounds, a finite spawn inside them; anything else is one WorldError."""
    try:
        world = load_world(str(path))
    except WorldError as exc:
        assert str(path) in str(exc)
        return
    x0, y0, x1, y1 = world.bounds
    assert all(math.isfinite(v) for v in world.bounds) and x0 < x1 and y0 < y1
    sx, sy, syaw = world.spawn
    assert all(math.isfinite(v) for v in world.spawn) and x0 <= sx <= x1 and y0 <= sy <= y1


@given(st.sampled_from(sorted(SHIPPED)), st.data())
def test_truncated_world_files(tmp_path_factory, name, data):
    text = SHIPPED[name]
    cut = data.draw(st.integers(0, len(text)))
    path = tmp_path_factory.mktemp("w") / "cut.yaml"
    path.write_bytes(text[:cut])
    check_world(path)


@given(st.binary(max_size=300))
def test_random_bytes_as_a_world(tmp_path_factory, blob):
    path = tmp_path_factory.mktemp("w") / "random.yaml"
    path.write_bytes(blob)
    check_world(path)


@given(st.sampled_from(sorted(SHIPPED)), st.sampled_from(FIELDS), values)
def test_a_field_replaced_by_anything(tmp_path_factory, name, field, value):
    data = yaml.safe_load(SHIPPED[name])
    data[field] = value
    path = tmp_path_factory.mktemp("w") / "mutated.yaml"
    path.write_text(yaml.safe_dump(data))
    check_world(path)


@given(
    st.floats(allow_subnormal=False),
    st.floats(allow_subnormal=False),
    st.floats(0.01, 5.0, allow_subnormal=False),
    st.floats(0.01, 5.0, allow_subnormal=False),
)
def test_any_twist_becomes_a_finite_command_within_limits(v, w, max_v, max_w):
    c = check_command(v, w, max_v, max_w)
    assert math.isfinite(c.linear) and math.isfinite(c.angular)
    assert abs(c.linear) <= max_v and abs(c.angular) <= max_w
    assert bool(c.problem) == (not (math.isfinite(v) and math.isfinite(w)) or abs(v) > max_v or abs(w) > max_w)


class Q:
    def __init__(self, x, y, z, w):
        self.x, self.y, self.z, self.w = x, y, z, w


@given(
    st.floats(-math.pi, math.pi, allow_subnormal=False),
    st.floats(1e-3, 1e3, allow_subnormal=False),
    st.floats(-0.01, 0.01, allow_subnormal=False),
    st.floats(-0.01, 0.01, allow_subnormal=False),
)
def test_yaw_of_a_non_unit_quaternion_is_the_rotations_yaw(yaw, scale, tilt_x, tilt_y):
    x, y, z, w = quaternion_from_yaw(yaw)
    got = yaw_from_quaternion(Q(scale * x, scale * y, scale * z, scale * w))
    assert abs(math.remainder(got - yaw, 2 * math.pi)) < 1e-9
    tilted = yaw_from_quaternion(Q(scale * (x + tilt_x), scale * (y + tilt_y), scale * z, scale * w))
    assert math.isfinite(tilted) and abs(math.remainder(tilted - yaw, 2 * math.pi)) < 0.1
