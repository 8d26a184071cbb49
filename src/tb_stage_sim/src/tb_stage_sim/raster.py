"""Ground-truth occupancy raster of a world: what a perfect SLAM map would be (map_server values 0 / 100)."""

from __future__ import annotations

import numpy as np

from tb_stage_sim.geometry import point_in_polygon
from tb_stage_sim.world import World


def rasterize(
    world: World, resolution: float = 0.05, margin: float = 0.1, core: float = 1.0
) -> tuple[np.ndarray, tuple[float, float]]:
    """(grid, origin): int8 grid[row = y, col = x] with 100 where a cell touches geometry, else 0; origin = the
    world coordinates of cell (0, 0)'s lower-left corner. Bounds are padded by `margin`.

    core < 1 marks only cells whose central `core` fraction the geometry passes through: a wall lying on a cell
    boundary then marks neither neighbour instead of both (which one a map puts it in is a matter of rounding)."""
    if not resolution > 0:
        raise ValueError(f"rasterize: resolution must be > 0, got {resolution}")
    x0, y0, x1, y1 = world.bounds
    ox, oy = x0 - margin, y0 - margin
    w = int(np.ceil((x1 - x0 + 2 * margin) / resolution))
    h = int(np.ceil((y1 - y0 + 2 * margin) / resolution))
    cx = ox + (np.arange(w) + 0.5) * resolution
    cy = oy + (np.arange(h) + 0.5) * resolution
    px, py = np.meshgrid(cx, cy)
    px, py = px.ravel(), py.ravel()
    occupied = np.zeros(px.shape, dtype=bool)
    if not 0 < core <= 1:
        raise ValueError(f"rasterize: core must be in (0, 1], got {core}")
    half = resolution / 2.0 * core
    for x1s, y1s, x2s, y2s in world.segments:  # a cell is occupied when the segment passes through it
        ex, ey = x2s - x1s, y2s - y1s
        t = np.clip(((px - x1s) * ex + (py - y1s) * ey) / (ex * ex + ey * ey), 0.0, 1.0)
        qx, qy = x1s + t * ex, y1s + t * ey
        occupied |= (np.abs(qx - px) <= half) & (np.abs(qy - py) <= half)
    for c in world.circle_list:
        occupied |= np.hypot(px - c.x, py - c.y) <= c.radius + half * 0.5
    for solid in world.solids:
        xs = [p[0] for p in solid.points]
        ys = [p[1] for p in solid.points]
        box = (px >= min(xs)) & (px <= max(xs)) & (py >= min(ys)) & (py <= max(ys))
        for i in np.nonzero(box)[0]:
            if point_in_polygon(px[i], py[i], solid.points):
                occupied[i] = True
    return np.where(occupied, 100, 0).astype(np.int8).reshape(h, w), (ox, oy)
