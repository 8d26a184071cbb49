"""Property-based: random, truncated and mutated map files, CARMEN logs, scans and OccupancyGrids give one clear
error or a sound result, never another exception or a silently wrong value."""

import math

import numpy as np
import yaml
from hypothesis import given
from hypothesis import strategies as st
from nav_msgs.msg import OccupancyGrid

from tb_slam.carmen import CarmenError, read_carmen
from tb_slam.grid import GridSpec
from tb_slam.mapio import MapFileError, load_map, save_map
from tb_slam.ros.msg_conversion import from_occupancy_grid
from tb_slam.scan import LaserScanError, prepare

values = st.recursive(
    st.none() | st.booleans() | st.floats(allow_nan=True, allow_subnormal=False) | st.integers() | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=3),
    max_leaves=8,
)
FIELDS = ["image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh", "mode"]


def saved(tmp_path):
    grid = np.full((12, 20), -1, dtype=np.int8)
    grid[2:10, 3:17] = 0
    grid[5, 3:17] = 100
    return save_map(tmp_path / "m", grid, GridSpec(-1.0, -0.5, 0.05, 20, 12)), grid


def check_map(path, shape=None) -> None:
    try:
        m = load_map(path)
    except MapFileError as exc:
        assert str(path) in str(exc)
        return
    assert m.grid.dtype == np.int8 and m.grid.shape == (m.spec.height, m.spec.width)
    assert m.spec.resolution > 0 and math.isfinite(m.spec.origin_x) and math.isfinite(m.spec.origin_y)
    assert set(np.unique(m.grid)) <= set(range(-1, 101)) | set(range(0, 256))
    if shape is not None:
        assert m.grid.shape == shape


@given(st.sampled_from(FIELDS), values)
def test_a_map_yaml_field_replaced_by_anything(tmp_path_factory, field, value):
    (yaml_path, _), grid = saved(tmp_path_factory.mktemp("m"))
    meta = yaml.safe_load(yaml_path.read_text())
    meta[field] = value
    yaml_path.write_text(yaml.safe_dump(meta))
    check_map(yaml_path)


@given(st.data())
def test_truncated_map_yaml_and_image(tmp_path_factory, data):
    (yaml_path, image_path), grid = saved(tmp_path_factory.mktemp("m"))
    which = data.draw(st.sampled_from([yaml_path, image_path]))
    blob = which.read_bytes()
    which.write_bytes(blob[: data.draw(st.integers(0, len(blob) - 1))])
    check_map(yaml_path)


@given(st.binary(max_size=400), st.booleans())
def test_random_bytes_as_a_map_file(tmp_path_factory, blob, as_image):
    (yaml_path, image_path), _ = saved(tmp_path_factory.mktemp("m"))
    (image_path if as_image else yaml_path).write_bytes(blob)
    check_map(yaml_path)


@given(st.lists(st.text(alphabet="FLASER 0123456789.-e\n", max_size=60), max_size=6))
def test_random_carmen_lines(tmp_path_factory, lines):
    path = tmp_path_factory.mktemp("c") / "log.clf"
    path.write_text("\n".join(lines))
    try:
        log = read_carmen(path)
    except CarmenError as exc:
        assert str(path) in str(exc)
        return
    assert len(log.ranges) == len(log.odometry) > 0


@given(
    st.lists(st.floats(allow_nan=True, allow_infinity=True, width=32, allow_subnormal=False), max_size=400),
    st.floats(allow_nan=True, allow_subnormal=False),
    st.floats(allow_nan=True, allow_subnormal=False),
    st.floats(allow_nan=True, allow_subnormal=False),
    st.floats(allow_nan=True, allow_subnormal=False),
)
def test_any_laser_scan_fields(ranges, angle_min, increment, range_min, range_max):
    try:
        beams = prepare(ranges, angle_min, increment, range_min, range_max, where="/scan")
    except LaserScanError as exc:
        assert "/scan" in str(exc)
        return
    for part in (beams.ranges, beams.cos, beams.sin):
        assert np.all(np.isfinite(part))
    r = beams.ranges
    assert np.all((r == 0.0) | ((r >= range_min) & (r <= range_max)))


@given(
    st.integers(0, 40),
    st.integers(0, 40),
    st.integers(0, 1700),
    st.floats(allow_nan=True, allow_subnormal=False),
    st.floats(allow_nan=True, allow_subnormal=False),
    st.floats(-1.0, 1.0, allow_subnormal=False),
)
def test_any_occupancy_grid(width, height, n, resolution, origin_x, qz):
    msg = OccupancyGrid()
    msg.info.width, msg.info.height, msg.info.resolution = width, height, resolution
    msg.info.origin.position.x = origin_x
    msg.info.origin.orientation.z = qz
    msg.info.origin.orientation.w = 1.0
    msg.data = [(i * 37) % 201 - 100 for i in range(n)]
    try:
        grid, spec = from_occupancy_grid(msg, "/map")
    except ValueError as exc:
        assert "/map" in str(exc)
        return
    assert grid.shape == (height, width) == (spec.height, spec.width)
    assert spec.resolution > 0 and math.isfinite(spec.origin_x)
