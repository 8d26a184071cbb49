"""Collision of the robot disc with world geometry, and collision-checked motion over fixed substeps."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tb_stage_sim.kinematics import integrate_arc


@njit(cache=True)
def disc_clearance(
    x: float, y: float, radius: float, segs: np.ndarray, circles: np.ndarray
) -> tuple[float, float, float]:
    """(gap, cx, cy): gap between the disc and the closest geometry (< 0 = penetration), and that closest point."""
    best = math.inf
    bx = by = 0.0
    for j in range(segs.shape[0]):
        x1, y1, x2, y2 = segs[j, 0], segs[j, 1], segs[j, 2], segs[j, 3]
        ex, ey = x2 - x1, y2 - y1
        t = ((x - x1) * ex + (y - y1) * ey) / (ex * ex + ey * ey)
        t = min(1.0, max(0.0, t))
        px, py = x1 + t * ex, y1 + t * ey
        d = math.hypot(x - px, y - py) - radius
        if d < best:
            best, bx, by = d, px, py
    for j in range(circles.shape[0]):
        cx, cy, r = circles[j, 0], circles[j, 1], circles[j, 2]
        dist = math.hypot(x - cx, y - cy)
        d = dist - r - radius
        if d < best:
            best = d
            if dist > 0.0:
                bx, by = cx + (x - cx) * r / dist, cy + (y - cy) * r / dist
            else:
                bx, by = cx + r, cy
    return best, bx, by


@njit(cache=True)
def advance(
    x: float,
    y: float,
    th: float,
    v: float,
    w: float,
    dt: float,
    substeps: int,
    radius: float,
    segs: np.ndarray,
    circles: np.ndarray,
) -> tuple[float, float, float, float, bool, float, float]:
    """Drive (v, w) for dt in `substeps` equal arcs, stopping at the first contact.

    Returns (x, y, th, driven_time, collided, contact_x, contact_y). A substep is refused only when it would
    deepen a penetration, so a robot touching a wall can still turn away or back off. The refused substep is
    bisected so the robot stops at contact instead of up to one substep short of it.
    """
    h = dt / substeps
    gap, _, _ = disc_clearance(x, y, radius, segs, circles)
    for k in range(substeps):
        nx, ny, nth = integrate_arc(x, y, th, v, w, h)
        ngap, cx, cy = disc_clearance(nx, ny, radius, segs, circles)
        if ngap < 0.0 and ngap < gap:
            lo, hi = 0.0, 1.0
            for _ in range(30):
                mid = 0.5 * (lo + hi)
                mx, my, _mth = integrate_arc(x, y, th, v, w, mid * h)
                mgap, _, _ = disc_clearance(mx, my, radius, segs, circles)
                if mgap < 0.0 and mgap < gap:
                    hi = mid
                else:
                    lo = mid
            fx, fy, fth = integrate_arc(x, y, th, v, w, lo * h)
            return fx, fy, fth, (k + lo) * h, True, cx, cy
        x, y, th, gap = nx, ny, nth, ngap
    return x, y, th, dt, False, 0.0, 0.0
