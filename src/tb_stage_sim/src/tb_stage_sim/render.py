"""rviz-free views: a world with optional trajectory, goals, robot and scan, rendered to PNG."""

from __future__ import annotations

import argparse
import csv
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.patches import Circle as CirclePatch
from matplotlib.patches import Polygon as PolygonPatch

from tb_common import burger
from tb_stage_sim.config import LidarConfig
from tb_stage_sim.errors import WorldError
from tb_stage_sim.kinematics import integrate_arc
from tb_stage_sim.world import World, load_world


def scan_points(
    pose: tuple[float, float, float], ranges: np.ndarray, lidar: LidarConfig
) -> tuple[np.ndarray, np.ndarray]:
    """World coordinates of the valid returns of one scan taken at `pose` (base_footprint in the world)."""
    x, y, th = pose
    ox = x + math.cos(th) * lidar.mount_x - math.sin(th) * lidar.mount_y
    oy = y + math.sin(th) * lidar.mount_x + math.cos(th) * lidar.mount_y
    r = np.asarray(ranges, dtype=float)
    angles = th + lidar.angle_min + lidar.angle_increment * np.arange(len(r))
    ok = np.isfinite(r) & (r >= lidar.range_min) & (r <= lidar.range_max)
    return ox + r[ok] * np.cos(angles[ok]), oy + r[ok] * np.sin(angles[ok])


@dataclass(frozen=True)
class Occupancy:
    """An occupancy grid to draw: grid[row = y, col = x] in -1/0..100, cell (0, 0)'s corner at `origin`."""

    grid: np.ndarray
    resolution: float
    origin: tuple[float, float]

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        h, w = self.grid.shape
        ox, oy = self.origin
        return ox, oy, ox + w * self.resolution, oy + h * self.resolution


def arc_points(start: tuple[float, float, float], v: float, w: float, horizon: float, dt: float = 0.1) -> np.ndarray:
    """Positions along the constant-(v, w) arc from `start`, as a DWA simulates it."""
    x, y, th = start
    points = [(x, y)]
    for _ in range(max(1, round(horizon / dt))):
        x, y, th = integrate_arc(x, y, th, v, w, dt)
        points.append((x, y))
    return np.asarray(points)


def render_scene(
    out: str | Path,
    world: World | None = None,
    occupancy: Occupancy | None = None,
    trajectory: Sequence[tuple[float, float]] | None = None,
    goals: Sequence[tuple[float, float]] | None = None,
    robot: tuple[float, float, float] | None = None,
    scan: np.ndarray | None = None,
    lidar: LidarConfig | None = None,
    robot_radius: float = burger.RADIUS,
    arcs: Sequence[tuple[np.ndarray, bool]] | None = None,
    chosen: np.ndarray | None = None,
    takeovers: Sequence[tuple[float, float]] | None = None,
    title: str | None = None,
) -> Path:
    """One PNG of whatever layers are given: a map (occupancy grid) and/or a world's geometry, the trajectory,
    goals, the robot and its scan, the DWA's arcs (admissible or not) and the chosen one, and takeover points."""
    if world is not None:
        bounds = world.bounds
    elif occupancy is not None:
        bounds = occupancy.bounds
    else:
        raise ValueError("render_scene: needs a world or an occupancy grid to draw on")
    x0, y0, x1, y1 = bounds
    fig, ax = plt.subplots(figsize=(7, max(2.0, 7 * (y1 - y0) / max(x1 - x0, 1e-6))))
    if occupancy is not None:
        g = np.asarray(occupancy.grid, dtype=float)
        shade = np.where(g < 0, 0.8, 1.0 - np.clip(g, 0, 100) / 100.0)  # unknown grey, free white, occupied black
        ox0, oy0, ox1, oy1 = occupancy.bounds
        ax.imshow(shade, cmap="gray", vmin=0, vmax=1, origin="lower", extent=(ox0, ox1, oy0, oy1), interpolation="none")
    if world is not None:
        for solid in world.solids:
            ax.add_patch(PolygonPatch(solid.points, closed=True, facecolor="0.55", edgecolor="0.2", alpha=0.8))
        for c in world.circle_list:
            ax.add_patch(CirclePatch((c.x, c.y), c.radius, facecolor="0.55", edgecolor="0.2", alpha=0.8))
        for wx1, wy1, wx2, wy2 in world.wall_list:
            ax.plot([wx1, wx2], [wy1, wy2], color="0.1", lw=3, solid_capstyle="butt")
    if trajectory is not None and len(trajectory):
        t = np.asarray(trajectory, dtype=float)
        ax.plot(t[:, 0], t[:, 1], color="tab:blue", lw=1.5, label="trajectory")
        ax.plot(*t[0, :2], "o", color="tab:blue", ms=5)
    for points, ok in arcs or []:
        ax.plot(points[:, 0], points[:, 1], color="0.6" if ok else "tab:pink", lw=0.6, alpha=0.7)
    if chosen is not None:
        ax.plot(chosen[:, 0], chosen[:, 1], color="tab:orange", lw=2.5, label="DWA choice")
    if takeovers:
        k = np.asarray(takeovers, dtype=float)
        ax.plot(k[:, 0], k[:, 1], "x", color="tab:purple", ms=8, mew=2, label="DWA took over")
    if goals:
        g = np.asarray(goals, dtype=float)
        ax.plot(g[:, 0], g[:, 1], "*", color="tab:green", ms=14, label="goal")
    if robot is not None:
        x, y, th = robot
        ax.add_patch(CirclePatch((x, y), robot_radius, facecolor="none", edgecolor="tab:red", lw=1.5))
        ax.plot([x, x + robot_radius * math.cos(th)], [y, y + robot_radius * math.sin(th)], color="tab:red", lw=1.5)
        if scan is not None:
            sx, sy = scan_points(robot, scan, lidar or LidarConfig())
            ax.plot(sx, sy, ".", color="tab:red", ms=2.5, label="last scan")
    ax.set_xlim(x0 - 0.1, x1 + 0.1)
    ax.set_ylim(y0 - 0.1, y1 + 0.1)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.set_title(title or (world.name if world is not None else "map"))
    if ax.get_legend_handles_labels()[0]:
        ax.legend(loc="upper right", fontsize=8)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.with_name(out.name + ".tmp.png")
    fig.savefig(tmp, dpi=110, bbox_inches="tight")  # whole frames only: a viewer never reads half a PNG
    plt.close(fig)
    tmp.replace(out)
    return out


def render_world(world: World, out: str | Path, **layers) -> Path:
    """A world (its geometry) with optional layers; see render_scene."""
    return render_scene(out, world=world, **layers)


def read_trajectory_csv(path: str | Path) -> list[tuple[float, float]]:
    """A CSV with 'x' and 'y' columns (other columns ignored)."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        if not reader.fieldnames or not {"x", "y"} <= set(reader.fieldnames):
            raise ValueError(f"{path}: expected CSV columns 'x' and 'y', got {reader.fieldnames}")
        rows = []
        for line, row in enumerate(reader, start=2):
            try:
                rows.append((float(row["x"]), float(row["y"])))
            except (TypeError, ValueError):
                raise ValueError(f"{path}: line {line}: expected numbers in 'x' and 'y', got {row}") from None
        return rows


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description="Render a world (and optionally a trajectory and goals) to PNG.")
    parser.add_argument("world", help="shipped world name or path to a world YAML")
    parser.add_argument("-o", "--out", required=True, help="output PNG path")
    parser.add_argument("--trajectory", help="CSV with x,y columns")
    parser.add_argument("--goal", action="append", default=[], metavar="X,Y", help="a goal to mark (repeatable)")
    args = parser.parse_args(argv)
    try:
        world = load_world(args.world)
        traj = read_trajectory_csv(args.trajectory) if args.trajectory else None
        goals = [tuple(float(v) for v in g.split(",")) for g in args.goal]
    except (WorldError, ValueError, OSError) as exc:
        print(f"render_world: {exc}", file=sys.stderr)
        return 2
    print(render_world(world, args.out, trajectory=traj, goals=goals))
    return 0


if __name__ == "__main__":
    sys.exit(main())
