import math

import numpy as np
import pytest
import yaml

from tb_stage_sim.errors import WorldError
from tb_stage_sim.world import available_worlds, load_world

BASE = {"bounds": [-2.0, -2.0, 2.0, 2.0], "spawn": [0.0, 0.0, 0.0]}


def write(tmp_path, data, name="w.yaml"):
    path = tmp_path / name
    path.write_text(data if isinstance(data, str) else yaml.safe_dump(data))
    return path


def test_shipped_worlds():
    assert available_worlds() == ["arena_4x4", "house", "maze_physical", "turtlebot3_world"]
    arena = load_world("arena_4x4")
    x0, y0, x1, y1 = arena.bounds
    assert (x1 - x0) * (y1 - y0) == pytest.approx(16.0)
    assert len(arena.solids) == 0 and len(arena.circle_list) == 0
    maze = load_world("maze_physical")
    x0, y0, x1, y1 = maze.bounds
    assert (x1 - x0, y1 - y0) == pytest.approx((3.75, 2.75))
    names = {s.name for s in maze.solids} | {c.name for c in maze.circle_list}
    assert {"wall_a", "wall_b", "static_robot", "router"} <= names
    assert sum(n.startswith("router_box") for n in names) == 3


def reachable(world, start, clearance: float, cell: float = 0.05) -> set[tuple[int, int]]:
    """The grid cells whose centre a disc of `clearance` reaches from `start` through free cells (4-connected)."""
    x0, y0, x1, y1 = world.bounds
    free = {
        (i, j)
        for i in range(int((x1 - x0) / cell))
        for j in range(int((y1 - y0) / cell))
        if world.is_free(x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell, clearance)
    }
    seed = (int((start[0] - x0) / cell), int((start[1] - y0) / cell))
    seen, todo = {seed}, [seed]
    while todo:
        i, j = todo.pop()
        for n in ((i + 1, j), (i - 1, j), (i, j + 1), (i, j - 1)):
            if n in free and n not in seen:
                seen.add(n)
                todo.append(n)
    return seen


@pytest.mark.parametrize("name", ["turtlebot3_world", "house"])
def test_every_goal_of_the_new_worlds_is_reachable_from_the_spawn_by_the_burger(name):
    world = load_world(name)
    assert world.is_free(world.spawn[0], world.spawn[1], 0.105)
    cells = reachable(world, world.spawn, 0.12)  # the body disc and a cell's worth of margin through every door
    rng = np.random.default_rng(0)
    x0, y0 = world.bounds[:2]
    for x, y in (world.sample_free_point(rng) for _ in range(300)):
        assert (int((x - x0) / 0.05), int((y - y0) / 0.05)) in cells, (name, x, y)


def test_turtlebot3_world_has_robotis_pillars_and_spawn():
    world = load_world("turtlebot3_world")
    pillars = sorted(((c.x, c.y), c.radius) for c in world.circle_list)
    grid = sorted(((x, y), 0.15) for x in (-1.1, 0.0, 1.1) for y in (-1.1, 0.0, 1.1))
    assert pillars == grid
    assert tuple(world.spawn) == (-2.0, -0.5, 0.0)


def test_goal_sampling_is_free_and_seeded(maze):
    rng_a, rng_b = np.random.default_rng(4), np.random.default_rng(4)
    pts = [maze.sample_free_point(rng_a) for _ in range(200)]
    assert pts == [maze.sample_free_point(rng_b) for _ in range(200)]
    assert all(maze.clearance(x, y) >= 0.25 - 1e-9 for x, y in pts)


def test_unknown_world_lists_available():
    with pytest.raises(
        WorldError, match=r"unknown world 'nope'; available worlds: arena_4x4, house, maze_physical, turtlebot3_world"
    ):
        load_world("nope")


def test_missing_file(tmp_path):
    with pytest.raises(WorldError, match="not found"):
        load_world(str(tmp_path / "missing.yaml"))


def test_not_yaml(tmp_path):
    path = write(tmp_path, "bounds: [1, 2\nspawn: {")
    with pytest.raises(WorldError, match=rf"{path}: not valid YAML \(line"):
        load_world(str(path))


CASES = [
    ("[1, 2, 3]", "expected a YAML mapping"),
    ({**BASE, "wals": []}, r"unknown field\(s\) \['wals'\]"),
    ({"spawn": [0, 0, 0]}, "field 'bounds': missing"),
    ({**BASE, "bounds": [1, 1, 0, 2]}, "field 'bounds': expected"),
    ({**BASE, "bounds": [0, 0, "a", 2]}, r"field 'bounds\[2\]': expected a finite number, got 'a'"),
    ({**BASE, "walls": [[0, 0, 1]]}, r"field 'walls\[0\]': expected a list of 4 numbers"),
    ({**BASE, "walls": [[1, 1, 1, 1]]}, r"field 'walls\[0\]': expected a segment of non-zero length"),
    ({**BASE, "walls": [[0, 0, 5, 0]]}, r"field 'walls\[0\]': expected geometry inside bounds"),
    ({**BASE, "walls": "x"}, r"field 'walls': expected a list"),
    ({**BASE, "boxes": [{"center": [1, 1], "size": [0, 1]}]}, r"field 'boxes\[0\].size': expected two positive"),
    ({**BASE, "boxes": [{"size": [1, 1]}]}, r"field 'boxes\[0\]': missing key\(s\) \['center'\]"),
    ({**BASE, "boxes": [{"center": [1, 1], "size": [1, 1], "colour": 1}]}, r"boxes\[0\]': expected only keys"),
    ({**BASE, "boxes": [{"center": [1, 1], "size": [1, 1], "yaw": None}]}, r"boxes\[0\].yaw': expected a finite"),
    ({**BASE, "polygons": [{"points": [[0, 1], [1, 1]]}]}, r"polygons\[0\].points': expected a list of at least 3"),
    ({**BASE, "polygons": [{"points": [[0, 1], [1, 1], [2, 1]]}]}, "a polygon of non-zero area"),
    ({**BASE, "polygons": [{"points": [[0.5, 0.5], [1.5, 1.5], [1.5, 0.5], [0.5, 1.5]]}]}, "not self-intersecting"),
    ({**BASE, "circles": [{"center": [1, 1], "radius": -0.1}]}, r"circles\[0\].radius': expected a positive"),
    ({**BASE, "circles": [{"center": [1.9, 1], "radius": 0.5}]}, r"circles\[0\]': expected geometry inside"),
    ({**BASE, "spawn": [0, 0]}, "field 'spawn': expected a list of 3 numbers"),
    ({**BASE, "spawn": [0, 0, math.nan]}, r"field 'spawn\[2\]': expected a finite number"),
    (
        {**BASE, "boxes": [{"center": [0, 0], "size": [1, 1]}]},
        "field 'spawn': expected a pose whose 0.105 m robot disc",
    ),
    ({**BASE, "walls": [[0.05, -1, 0.05, 1]]}, "field 'spawn': expected a pose"),
    ({**BASE, "spawn": [1.95, 0, 0]}, "field 'spawn': expected a pose"),
    ({**BASE, "goals": {"region": [0, 0, 1, 1], "points": [[1, 1]]}}, "exactly one of 'region' or 'points'"),
    ({**BASE, "goals": {"region": [0, 0, 3, 1]}}, r"goals.region': expected \[x_min, y_min, x_max, y_max\] inside"),
    ({**BASE, "goals": {"points": [[1, 1]], "clearance": -1}}, "goals.clearance': expected a non-negative"),
    (
        {**BASE, "circles": [{"center": [1, 1], "radius": 0.3}], "goals": {"points": [[1, 1]]}},
        r"goals.points\[0\]': expected a point with 0.3 m clearance",
    ),
]


@pytest.mark.parametrize("data,message", CASES)
def test_validation_errors_name_file_and_field(tmp_path, data, message):
    path = write(tmp_path, data)
    with pytest.raises(WorldError, match=message) as info:
        load_world(str(path))
    assert str(info.value).startswith(str(path))
    assert "\n" not in str(info.value)


def test_valid_world_with_every_shape(tmp_path):
    data = {
        **BASE,
        "walls": [[-1.5, -1.5, 1.5, -1.5]],
        "boxes": [{"center": [1, 1], "size": [0.2, 0.4], "yaw": 0.3, "name": "b"}],
        "polygons": [{"points": [[-1, 1], [-0.5, 1], [-0.75, 1.5]]}],
        "circles": [{"center": [1, -1], "radius": 0.2}],
        "goals": {"points": [[0.5, 0.5]], "clearance": 0.2},
    }
    world = load_world(str(write(tmp_path, data)))
    assert world.segments.shape == (1 + 4 + 3, 4)
    assert world.inside_solid(1.0, 1.0) and world.inside_solid(-0.75, 1.2) and world.inside_solid(1.0, -1.0)
    assert not world.is_free(1.0, 1.0, 0.0)
