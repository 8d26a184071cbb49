"""Where goals come from: a simulated world's free space, a fixed list, or the free space of an occupancy map.

All three draw candidates the same way and keep one only if it is far enough from the previous goal and from the
robot, so the episode protocol (§3.2) does not depend on the source. Everything here is ROS-free: the node hands
`MapGoalSampler` the OccupancyGrid's array, resolution and origin.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from tb_common.config import ConfigError
from tb_dql_agent.config import TaskConfig

Point = tuple[float, float]


class ConstrainedGoalSampler:
    """Draw candidates until one is `min_separation` from the previous goal and `min_robot_distance` from the robot."""

    def __init__(self, min_separation: float, min_robot_distance: float, max_tries: int = 1000):
        self.min_separation, self.min_robot_distance, self.max_tries = min_separation, min_robot_distance, max_tries

    def candidate(self, rng: np.random.Generator) -> Point:
        raise NotImplementedError

    def describe(self) -> str:
        raise NotImplementedError

    def __call__(self, rng: np.random.Generator, previous: Point | None, robot: Point) -> Point:
        for _ in range(self.max_tries):
            g = self.candidate(rng)
            if previous is not None and math.dist(g, previous) < self.min_separation:
                continue
            if math.dist(g, robot) < self.min_robot_distance:
                continue
            return (float(g[0]), float(g[1]))
        raise ValueError(
            f"{self.describe()}: no goal {self.min_separation} m from the previous one and "
            f"{self.min_robot_distance} m from the robot in {self.max_tries} draws"
        )


class WorldGoalSampler(ConstrainedGoalSampler):
    """A world's goal points, or else its goal region's free space with the world's goal clearance."""

    def __init__(self, world, min_separation: float, min_robot_distance: float, max_tries: int = 1000):
        super().__init__(min_separation, min_robot_distance, max_tries)
        self.world = world

    def candidate(self, rng: np.random.Generator) -> Point:
        points = self.world.goals.points
        if points:
            return points[int(rng.integers(len(points)))]
        return self.world.sample_free_point(rng)

    def describe(self) -> str:
        return f"world '{self.world.name}'"


def parse_points(value: object, source: str) -> list[Point]:
    """[[x, y], ...] of finite numbers; anything else is an error naming `source`."""
    if not isinstance(value, Sequence) or isinstance(value, str) or not value:
        raise ValueError(f"{source}: expected a non-empty list of [x, y] points, got {value!r}")
    points = []
    for i, p in enumerate(value):
        ok = isinstance(p, Sequence) and not isinstance(p, str) and len(p) == 2
        ok = ok and all(isinstance(c, int | float) and not isinstance(c, bool) and math.isfinite(c) for c in p)
        if not ok:
            raise ValueError(f"{source}[{i}]: expected [x, y] with finite numbers, got {p!r}")
        points.append((float(p[0]), float(p[1])))
    return points


class PointGoalSampler(ConstrainedGoalSampler):
    """Goals from a fixed list (e.g. spots taped on the lab floor)."""

    def __init__(self, points: Sequence[Point], min_separation: float, min_robot_distance: float, max_tries=1000):
        super().__init__(min_separation, min_robot_distance, max_tries)
        self.points = parse_points(points, "goals")

    def candidate(self, rng: np.random.Generator) -> Point:
        return self.points[int(rng.integers(len(self.points)))]

    def describe(self) -> str:
        return f"goal list of {len(self.points)} points"


def _disk_offsets(radius_cells: int) -> list[tuple[int, int]]:
    r = radius_cells
    return [(dy, dx) for dy in range(-r, r + 1) for dx in range(-r, r + 1) if dx * dx + dy * dy <= r * r]


def _shifted(mask: np.ndarray, dy: int, dx: int, fill: bool) -> np.ndarray:
    """mask moved by (dy, dx); cells shifted in from outside take `fill`."""
    out = np.full_like(mask, fill)
    h, w = mask.shape
    ys, yd = (slice(0, h - dy), slice(dy, h)) if dy >= 0 else (slice(-dy, h), slice(0, h + dy))
    xs, xd = (slice(0, w - dx), slice(dx, w)) if dx >= 0 else (slice(-dx, w), slice(0, w + dx))
    out[yd, xd] = mask[ys, xs]
    return out


def clear_cells(free: np.ndarray, radius_cells: int) -> np.ndarray:
    """Free cells whose every cell within `radius_cells` is free (the map's outside counts as not free)."""
    out = free.copy()
    for dy, dx in _disk_offsets(radius_cells):
        out &= _shifted(free, dy, dx, False)
    return out


def connected_to(mask: np.ndarray, seed: tuple[int, int]) -> np.ndarray:
    """The 4-connected component of `mask` that holds `seed` (row, col)."""
    region = np.zeros_like(mask)
    region[seed] = mask[seed]
    while True:
        grown = region | _shifted(region, 1, 0, False) | _shifted(region, -1, 0, False)
        grown |= _shifted(region, 0, 1, False) | _shifted(region, 0, -1, False)
        grown &= mask
        if np.array_equal(grown, region):
            return region
        region = grown


class MapGoalSampler(ConstrainedGoalSampler):
    """Goals on known-free cells of an occupancy map with `clearance` to anything occupied or unknown, in the part
    of the free space the robot can reach from `home` (a SLAM map also holds free cells seen through gaps)."""

    def __init__(
        self,
        grid: np.ndarray,
        resolution: float,
        origin: Point,
        clearance: float,
        robot_radius: float,
        home: Point,
        min_separation: float,
        min_robot_distance: float,
        free_threshold: int = 25,
        max_tries: int = 1000,
    ):
        super().__init__(min_separation, min_robot_distance, max_tries)
        grid = np.asarray(grid)
        if grid.ndim != 2 or grid.size == 0:
            raise ValueError(f"map: expected a non-empty 2D grid, got shape {grid.shape}")
        if not (math.isfinite(resolution) and resolution > 0):
            raise ValueError(f"map: resolution must be > 0, got {resolution}")
        if not all(math.isfinite(c) for c in origin):
            raise ValueError(f"map: origin must be finite, got {origin}")
        self.resolution, self.origin, self.clearance = (
            float(resolution),
            (float(origin[0]), float(origin[1])),
            clearance,
        )
        free = (grid >= 0) & (grid <= free_threshold)
        passable = clear_cells(free, math.ceil(robot_radius / resolution))
        seed = self._nearest(passable, home)
        if seed is None:
            raise ValueError(f"map: no free cell with {robot_radius} m clearance for the robot")
        reachable = connected_to(passable, seed)
        self.cells = np.argwhere(reachable & clear_cells(free, math.ceil(clearance / resolution)))
        if len(self.cells) == 0:
            raise ValueError(
                f"map: no reachable free cell with {clearance} m clearance "
                f"({int(free.sum())} free cells, {int(reachable.sum())} reachable from {home})"
            )

    def _nearest(self, mask: np.ndarray, point: Point) -> tuple[int, int] | None:
        cells = np.argwhere(mask)
        if len(cells) == 0:
            return None
        row = (point[1] - self.origin[1]) / self.resolution - 0.5
        col = (point[0] - self.origin[0]) / self.resolution - 0.5
        i = int(np.argmin((cells[:, 0] - row) ** 2 + (cells[:, 1] - col) ** 2))
        return int(cells[i, 0]), int(cells[i, 1])

    def candidate(self, rng: np.random.Generator) -> Point:
        row, col = self.cells[int(rng.integers(len(self.cells)))]
        return (
            self.origin[0] + (col + 0.5) * self.resolution,
            self.origin[1] + (row + 0.5) * self.resolution,
        )

    def describe(self) -> str:
        return f"map of {len(self.cells)} goal cells"


class RobotisGoalGrid:
    """turtlebot3_dqn's goals for stages 1-3 (respawnGoal.py): x and y drawn from -1.2 ... 1.2 m in 0.1 m steps,
    redrawn within 0.4 m on both axes of the stage-2 cylinders at (±0.6, ±0.6) or of the reset pose (0, 0), or
    within 1 m on both axes of the previous goal. ROBOTIS has no rule about the robot's own position (after a goal
    the robot stands on the previous one). Worked in tenths of a metre so the bounds are exact."""

    EXCLUDED = ((6, 6), (6, -6), (-6, 6), (-6, -6), (0, 0))

    def __init__(self, max_tries: int = 1000):
        self.max_tries = max_tries

    @classmethod
    def points(cls) -> list[Point]:
        """Every goal the grid can give."""
        cells = [(x, y) for x in range(-12, 13) for y in range(-12, 13)]
        return [(x / 10, y / 10) for x, y in cells if not cls._excluded(x, y)]

    @classmethod
    def _excluded(cls, x: int, y: int) -> bool:
        return any(abs(x - ox) <= 4 and abs(y - oy) <= 4 for ox, oy in cls.EXCLUDED)

    def __call__(self, rng: np.random.Generator, previous: Point | None, robot: Point) -> Point:
        for _ in range(self.max_tries):
            x, y = int(rng.integers(-12, 13)), int(rng.integers(-12, 13))
            if self._excluded(x, y):
                continue
            if previous is not None and abs(x - round(previous[0] * 10)) < 10 and abs(y - round(previous[1] * 10)) < 10:
                continue
            return (x / 10, y / 10)
        raise ValueError(f"ROBOTIS goal grid: no goal 1 m from {previous} in {self.max_tries} draws")


def world_goal_sampler(world, task: TaskConfig) -> ConstrainedGoalSampler | RobotisGoalGrid:
    """A simulated world's goals as task.goal_sampling says: ours (the world's goal region) or ROBOTIS's grid, which
    must lie in the world's free space with its goal clearance."""
    if task.goal_sampling == "ours":
        return WorldGoalSampler(world, task.goal_min_separation, task.goal_min_robot_distance)
    blocked = [p for p in RobotisGoalGrid.points() if not world.is_free(*p, world.goals.clearance)]
    if blocked:
        raise ConfigError(
            f"task.goal_sampling 'robotis': {len(blocked)} grid goals, e.g. {blocked[0]}, are not free with "
            f"{world.goals.clearance} m clearance in world '{world.name}' (the grid is for a 4 x 4 m arena at (0, 0))"
        )
    return RobotisGoalGrid()
