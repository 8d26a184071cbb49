"""World description: YAML loading, validation and compilation into raycast/collision geometry."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from tb_common import burger
from tb_common.paths import share
from tb_stage_sim.errors import WorldError
from tb_stage_sim.geometry import (
    box_corners,
    point_in_polygon,
    point_segment_distance,
    polygon_area,
    polygon_self_intersects,
    segments_of_polygon,
)


def worlds_dir() -> Path:
    """The worlds this package ships (share/tb_stage_sim/worlds in an install space)."""
    return share("tb_stage_sim", "worlds")


_TOP_LEVEL_KEYS = {"name", "description", "bounds", "walls", "boxes", "polygons", "circles", "spawn", "goals"}
_EPS = 1e-9


@dataclass(frozen=True)
class Circle:
    x: float
    y: float
    radius: float
    name: str = ""


@dataclass(frozen=True)
class Solid:
    """A closed obstacle (box or polygon) whose interior is not free space."""

    points: tuple[tuple[float, float], ...]
    name: str = ""


@dataclass(frozen=True)
class GoalSpec:
    """Where goals may be placed: a sampling region or a fixed list, with a clearance from geometry."""

    region: tuple[float, float, float, float] | None
    points: tuple[tuple[float, float], ...]
    clearance: float


@dataclass
class World:
    name: str
    source: str
    bounds: tuple[float, float, float, float]
    segments: np.ndarray  # (N, 4) float64 x1, y1, x2, y2: every wall and every solid's edge
    circles: np.ndarray  # (M, 3) float64 x, y, r
    solids: tuple[Solid, ...]
    circle_list: tuple[Circle, ...]
    wall_list: tuple[tuple[float, float, float, float], ...]
    spawn: tuple[float, float, float]
    goals: GoalSpec
    description: str = ""

    def clearance(self, x: float, y: float) -> float:
        """Distance from (x, y) to the closest geometry; negative inside a solid or circle."""
        d = math.inf
        for x1, y1, x2, y2 in self.segments:
            d = min(d, point_segment_distance(x, y, x1, y1, x2, y2))
        for cx, cy, r in self.circles:
            d = min(d, math.hypot(x - cx, y - cy) - r)
        if self.inside_solid(x, y):
            return -abs(d)
        return d

    def inside_solid(self, x: float, y: float) -> bool:
        if any(point_in_polygon(x, y, s.points) for s in self.solids):
            return True
        return any(math.hypot(x - c.x, y - c.y) < c.radius for c in self.circle_list)

    def is_free(self, x: float, y: float, clearance: float) -> bool:
        """True when a disc of radius `clearance` at (x, y) lies inside the bounds and touches no geometry."""
        x0, y0, x1, y1 = self.bounds
        c = clearance - _EPS  # touching is free
        if not (x0 + c <= x <= x1 - c and y0 + c <= y <= y1 - c):
            return False
        return self.clearance(x, y) >= c

    def sample_free_point(
        self, rng: np.random.Generator, clearance: float | None = None, max_tries: int = 10000
    ) -> tuple[float, float]:
        """A uniformly drawn point of the goal region (or of the bounds) with the given clearance."""
        clearance = self.goals.clearance if clearance is None else clearance
        x0, y0, x1, y1 = self.goals.region or self.bounds
        for _ in range(max_tries):
            x, y = rng.uniform(x0, x1), rng.uniform(y0, y1)
            if self.is_free(x, y, clearance):
                return float(x), float(y)
        raise WorldError(f"{self.source}: goals: no free point with clearance {clearance} m in {max_tries} draws")


def available_worlds() -> list[str]:
    return sorted(p.stem for p in worlds_dir().glob("*.yaml"))


def resolve_world(name_or_path: str) -> Path:
    """A shipped world's name ('maze_physical') or a path to a YAML file."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        if not path.is_file():
            raise WorldError(f"{name_or_path}: world file not found")
        return path
    shipped = worlds_dir() / f"{name_or_path}.yaml"
    if not shipped.is_file():
        raise WorldError(f"unknown world '{name_or_path}'; available worlds: {', '.join(available_worlds())}")
    return shipped


def load_world(name_or_path: str, robot_radius: float = burger.RADIUS) -> World:
    path = resolve_world(name_or_path)
    try:
        data = yaml.safe_load(path.read_text())
    except UnicodeDecodeError as exc:
        raise WorldError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from None
    except OSError as exc:
        raise WorldError(f"{path}: cannot be read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" (line {mark.line + 1})" if mark else ""
        raise WorldError(f"{path}: not valid YAML{where}: {getattr(exc, 'problem', exc)}") from None
    return parse_world(data, str(path), robot_radius)


class _Reader:
    """Typed field access that names the file and field in every error."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, field_name: str, expected: str, got: Any) -> WorldError:
        return WorldError(f"{self.source}: field '{field_name}': expected {expected}, got {got!r}")

    def number(self, value: Any, field_name: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise self.fail(field_name, "a finite number", value)
        return float(value)

    def numbers(self, value: Any, n: int, field_name: str) -> list[float]:
        if not isinstance(value, list | tuple) or len(value) != n:
            raise self.fail(field_name, f"a list of {n} numbers", value)
        return [self.number(v, f"{field_name}[{i}]") for i, v in enumerate(value)]

    def point(self, value: Any, field_name: str) -> tuple[float, float]:
        x, y = self.numbers(value, 2, field_name)
        return (x, y)

    def mapping(self, value: Any, field_name: str, keys: set[str], required: set[str]) -> dict:
        if not isinstance(value, dict):
            raise self.fail(field_name, f"a mapping with keys {sorted(keys)}", value)
        unknown = set(value) - keys
        if unknown:
            raise self.fail(field_name, f"only keys {sorted(keys)}", sorted(unknown))
        missing = required - set(value)
        if missing:
            raise WorldError(f"{self.source}: field '{field_name}': missing key(s) {sorted(missing)}")
        return value

    def items(self, data: dict, key: str) -> list:
        value = data.get(key, [])
        if value is None:
            return []
        if not isinstance(value, list):
            raise self.fail(key, "a list", value)
        return value

    def name(self, value: Any, field_name: str) -> str:
        if not isinstance(value, str):
            raise self.fail(field_name, "a string", value)
        return value


def parse_world(data: Any, source: str, robot_radius: float = burger.RADIUS) -> World:
    r = _Reader(source)
    if not isinstance(data, dict):
        raise WorldError(f"{source}: expected a YAML mapping at the top level, got {type(data).__name__}")
    unknown = set(data) - _TOP_LEVEL_KEYS
    if unknown:
        raise WorldError(f"{source}: unknown field(s) {sorted(unknown)}; allowed: {sorted(_TOP_LEVEL_KEYS)}")
    for key in ("bounds", "spawn"):
        if key not in data:
            raise WorldError(f"{source}: field '{key}': missing")

    bx0, by0, bx1, by1 = r.numbers(data["bounds"], 4, "bounds")
    if not (bx0 < bx1 and by0 < by1):
        raise r.fail("bounds", "[x_min, y_min, x_max, y_max] with x_min < x_max and y_min < y_max", data["bounds"])
    bounds = (bx0, by0, bx1, by1)

    def check_inside(points: list[tuple[float, float]], field_name: str) -> None:
        for px, py in points:
            if not (bx0 - _EPS <= px <= bx1 + _EPS and by0 - _EPS <= py <= by1 + _EPS):
                raise r.fail(field_name, f"geometry inside bounds {list(bounds)}", [px, py])

    segments: list[tuple[float, float, float, float]] = []
    walls: list[tuple[float, float, float, float]] = []
    for i, wall in enumerate(r.items(data, "walls")):
        fname = f"walls[{i}]"
        x1, y1, x2, y2 = r.numbers(wall, 4, fname)
        if math.hypot(x2 - x1, y2 - y1) < _EPS:
            raise r.fail(fname, "a segment of non-zero length", wall)
        check_inside([(x1, y1), (x2, y2)], fname)
        walls.append((x1, y1, x2, y2))
    segments.extend(walls)

    solids: list[Solid] = []
    for i, box in enumerate(r.items(data, "boxes")):
        fname = f"boxes[{i}]"
        box = r.mapping(box, fname, {"center", "size", "yaw", "name"}, {"center", "size"})
        cx, cy = r.numbers(box["center"], 2, f"{fname}.center")
        sx, sy = r.numbers(box["size"], 2, f"{fname}.size")
        if sx <= 0 or sy <= 0:
            raise r.fail(f"{fname}.size", "two positive numbers", box["size"])
        yaw = r.number(box.get("yaw", 0.0), f"{fname}.yaw")
        corners = box_corners(cx, cy, sx, sy, yaw)
        check_inside(corners, fname)
        solids.append(Solid(tuple(corners), r.name(box.get("name", ""), f"{fname}.name")))

    for i, poly in enumerate(r.items(data, "polygons")):
        fname = f"polygons[{i}]"
        poly = r.mapping(poly, fname, {"points", "name"}, {"points"})
        pts_raw = poly["points"]
        if not isinstance(pts_raw, list) or len(pts_raw) < 3:
            raise r.fail(f"{fname}.points", "a list of at least 3 [x, y] points", pts_raw)
        pts = [r.point(p, f"{fname}.points[{j}]") for j, p in enumerate(pts_raw)]
        if polygon_self_intersects(pts):
            raise r.fail(f"{fname}.points", "a simple (not self-intersecting) polygon", pts_raw)
        if abs(polygon_area(pts)) < 1e-9:
            raise r.fail(f"{fname}.points", "a polygon of non-zero area", pts_raw)
        check_inside(pts, fname)
        solids.append(Solid(tuple(pts), r.name(poly.get("name", ""), f"{fname}.name")))
    for solid in solids:
        segments.extend(segments_of_polygon(solid.points))

    circles: list[Circle] = []
    for i, circ in enumerate(r.items(data, "circles")):
        fname = f"circles[{i}]"
        circ = r.mapping(circ, fname, {"center", "radius", "name"}, {"center", "radius"})
        cx, cy = r.numbers(circ["center"], 2, f"{fname}.center")
        rad = r.number(circ["radius"], f"{fname}.radius")
        if rad <= 0:
            raise r.fail(f"{fname}.radius", "a positive number", circ["radius"])
        check_inside([(cx - rad, cy - rad), (cx + rad, cy + rad)], fname)
        circles.append(Circle(cx, cy, rad, r.name(circ.get("name", ""), f"{fname}.name")))

    sx, sy, syaw = r.numbers(data["spawn"], 3, "spawn")
    goals = _parse_goals(r, data.get("goals"), bounds)
    world = World(
        name=r.name(data.get("name", Path(source).stem), "name"),
        source=source,
        bounds=bounds,
        segments=np.array(segments, dtype=np.float64).reshape(-1, 4),
        circles=np.array([(c.x, c.y, c.radius) for c in circles], dtype=np.float64).reshape(-1, 3),
        solids=tuple(solids),
        circle_list=tuple(circles),
        wall_list=tuple(walls),
        spawn=(sx, sy, syaw),
        goals=goals,
        description=r.name(data.get("description", ""), "description"),
    )
    if not world.is_free(sx, sy, robot_radius):
        raise r.fail(
            "spawn", f"a pose whose {robot_radius} m robot disc is inside bounds and clear of obstacles", data["spawn"]
        )
    for j, (gx, gy) in enumerate(goals.points):
        if not world.is_free(gx, gy, goals.clearance):
            raise r.fail(f"goals.points[{j}]", f"a point with {goals.clearance} m clearance from obstacles", [gx, gy])
    return world


def _parse_goals(r: _Reader, value: Any, bounds: tuple[float, float, float, float]) -> GoalSpec:
    if value is None:
        return GoalSpec(region=None, points=(), clearance=0.3)
    value = r.mapping(value, "goals", {"region", "points", "clearance"}, set())
    if ("region" in value) == ("points" in value):
        raise r.fail("goals", "exactly one of 'region' or 'points'", sorted(value))
    clearance = r.number(value.get("clearance", 0.3), "goals.clearance")
    if clearance < 0:
        raise r.fail("goals.clearance", "a non-negative number", clearance)
    if "region" in value:
        x0, y0, x1, y1 = r.numbers(value["region"], 4, "goals.region")
        b = bounds
        if not (x0 < x1 and y0 < y1 and b[0] <= x0 and b[1] <= y0 and x1 <= b[2] and y1 <= b[3]):
            raise r.fail("goals.region", f"[x_min, y_min, x_max, y_max] inside bounds {list(b)}", value["region"])
        return GoalSpec(region=(x0, y0, x1, y1), points=(), clearance=clearance)
    pts_raw = value["points"]
    if not isinstance(pts_raw, list) or not pts_raw:
        raise r.fail("goals.points", "a non-empty list of [x, y] points", pts_raw)
    pts = tuple(r.point(p, f"goals.points[{j}]") for j, p in enumerate(pts_raw))
    return GoalSpec(region=None, points=pts, clearance=clearance)
