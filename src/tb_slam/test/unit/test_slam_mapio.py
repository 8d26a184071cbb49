import cv2
import numpy as np
import pytest
import yaml

from tb_slam.grid import GridSpec
from tb_slam.mapio import MapFileError, load_map, save_map

SPEC = GridSpec(-1.0, -2.0, 0.05, 4, 3)
GRID = np.array([[0, 0, 100, -1], [0, 100, -1, -1], [100, 0, 0, 0]], dtype=np.int8)


def test_round_trip_in_map_server_conventions(tmp_path):
    yaml_path, image_path = save_map(tmp_path / "maze", GRID, SPEC)
    meta = yaml.safe_load(yaml_path.read_text())
    assert meta == {
        "image": "maze.pgm",
        "resolution": 0.05,
        "origin": [-1.0, -2.0, 0.0],
        "negate": 0,
        "occupied_thresh": 0.65,
        "free_thresh": 0.196,
    }
    pixels = cv2.imread(str(image_path), cv2.IMREAD_UNCHANGED)
    assert pixels[0].tolist() == [0, 254, 254, 254]  # image row 0 = the top row of the map (highest y)
    assert pixels[2].tolist() == [254, 254, 0, 205]
    loaded = load_map(yaml_path)
    np.testing.assert_array_equal(loaded.grid, GRID)
    assert loaded.spec == SPEC and loaded.origin_yaw == 0.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["maze.pgm", "maze.yaml"]  # no temporary left behind


def test_negate_scale_and_colour_images(tmp_path):
    pixels = np.array([[0, 128, 255]], dtype=np.uint8)
    cv2.imwrite(str(tmp_path / "g.png"), np.dstack([pixels] * 3))
    base = {"image": "g.png", "resolution": 0.1, "origin": [0, 0, 0], "occupied_thresh": 0.65, "free_thresh": 0.2}
    (tmp_path / "a.yaml").write_text(yaml.safe_dump(base))
    assert load_map(tmp_path / "a.yaml").grid.tolist() == [[100, -1, 0]]
    (tmp_path / "b.yaml").write_text(yaml.safe_dump({**base, "negate": 1}))
    assert load_map(tmp_path / "b.yaml").grid.tolist() == [[0, -1, 100]]
    (tmp_path / "c.yaml").write_text(yaml.safe_dump({**base, "mode": "scale"}))
    assert load_map(tmp_path / "c.yaml").grid[0, 1] == round(99 * (127 / 255 - 0.2) / 0.45)


@pytest.mark.parametrize(
    ("meta", "match"),
    [
        ({"resolution": 0.05, "origin": [0, 0, 0]}, "field 'image' is missing"),
        ({"image": "m.pgm", "resolution": -1, "origin": [0, 0, 0]}, "'resolution': expected > 0"),
        ({"image": "m.pgm", "resolution": 0.05, "origin": [0, 0]}, "'origin'"),
        ({"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, ".nan"]}, "'origin'"),
        ({"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, 0], "negate": 2}, "'negate'"),
        ({"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, 0], "free_thresh": 0.9}, "free < occupied"),
        ({"image": "m.pgm", "resolution": 0.05, "origin": [0, 0, 0], "mode": "odd"}, "'mode'"),
        ({"image": "missing.pgm", "resolution": 0.05, "origin": [0, 0, 0]}, "no such file"),
        ({"image": "junk.pgm", "resolution": 0.05, "origin": [0, 0, 0]}, "not an image"),
    ],
)
def test_bad_map_files_name_the_file_and_field(tmp_path, meta, match):
    save_map(tmp_path / "m", GRID, SPEC)
    (tmp_path / "junk.pgm").write_bytes(b"P5 not really")
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(meta))
    with pytest.raises(MapFileError, match=match) as err:
        load_map(path)
    assert str(path) in str(err.value)


@pytest.mark.parametrize("text", ["image: [unclosed", "just a string", ""])
def test_malformed_yaml(tmp_path, text):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(MapFileError, match="bad.yaml"):
        load_map(path)


def test_missing_yaml_and_unwritable_target(tmp_path):
    with pytest.raises(MapFileError, match="cannot read"):
        load_map(tmp_path / "nope.yaml")
    with pytest.raises(MapFileError, match="cannot write"):
        save_map(tmp_path / "no_such_dir" / "m", GRID, SPEC)
    with pytest.raises(MapFileError, match="shape"):
        save_map(tmp_path / "m", GRID[:2], SPEC)
