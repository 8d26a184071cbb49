"""Small exact 2D geometry helpers used when loading and validating worlds (not on the per-step hot path)."""

from __future__ import annotations

import math
from collections.abc import Sequence

Point = tuple[float, float]


def box_corners(cx: float, cy: float, sx: float, sy: float, yaw: float) -> list[Point]:
    """Corners of a rectangle, counter-clockwise."""
    c, s = math.cos(yaw), math.sin(yaw)
    hx, hy = sx / 2.0, sy / 2.0
    return [(cx + c * dx - s * dy, cy + s * dx + c * dy) for dx, dy in ((-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy))]


def segments_of_polygon(points: Sequence[Point]) -> list[tuple[float, float, float, float]]:
    n = len(points)
    return [(*points[i], *points[(i + 1) % n]) for i in range(n)]


def polygon_area(points: Sequence[Point]) -> float:
    """Signed area (positive when counter-clockwise)."""
    n = len(points)
    return 0.5 * sum(points[i][0] * points[(i + 1) % n][1] - points[(i + 1) % n][0] * points[i][1] for i in range(n))


def _cross(ax: float, ay: float, bx: float, by: float) -> float:
    return ax * by - ay * bx


def segments_intersect(a: Point, b: Point, c: Point, d: Point) -> bool:
    """Closed segments ab and cd share at least one point."""

    def orient(p: Point, q: Point, r: Point) -> float:
        return _cross(q[0] - p[0], q[1] - p[1], r[0] - p[0], r[1] - p[1])

    def on_segment(p: Point, q: Point, r: Point) -> bool:
        return (
            min(p[0], q[0]) - 1e-12 <= r[0] <= max(p[0], q[0]) + 1e-12
            and min(p[1], q[1]) - 1e-12 <= r[1] <= max(p[1], q[1]) + 1e-12
        )

    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    if ((o1 > 0) != (o2 > 0)) and ((o3 > 0) != (o4 > 0)) and o1 != 0 and o2 != 0 and o3 != 0 and o4 != 0:
        return True
    return (
        (o1 == 0 and on_segment(a, b, c))
        or (o2 == 0 and on_segment(a, b, d))
        or (o3 == 0 and on_segment(c, d, a))
        or (o4 == 0 and on_segment(c, d, b))
    )


def polygon_self_intersects(points: Sequence[Point]) -> bool:
    n = len(points)
    edges = [(points[i], points[(i + 1) % n]) for i in range(n)]
    for i in range(n):
        for j in range(i + 1, n):
            if j == i + 1 or (i == 0 and j == n - 1):
                continue  # neighbouring edges share a vertex by construction
            if segments_intersect(*edges[i], *edges[j]):
                return True
    return False


def point_in_polygon(x: float, y: float, points: Sequence[Point]) -> bool:
    """Even-odd rule; points on the boundary may go either way (callers also test the distance to the edges)."""
    inside = False
    n = len(points)
    for i in range(n):
        x1, y1 = points[i]
        x2, y2 = points[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
    return inside


def closest_point_on_segment(x: float, y: float, x1: float, y1: float, x2: float, y2: float) -> Point:
    ex, ey = x2 - x1, y2 - y1
    t = ((x - x1) * ex + (y - y1) * ey) / (ex * ex + ey * ey)
    t = min(1.0, max(0.0, t))
    return x1 + t * ex, y1 + t * ey


def point_segment_distance(x: float, y: float, x1: float, y1: float, x2: float, y2: float) -> float:
    px, py = closest_point_on_segment(x, y, x1, y1, x2, y2)
    return math.hypot(x - px, y - py)
