"""Exact 2D ray casting against segments and circles, for every beam of a scan.

`cast_rays` is the compiled kernel used by the simulator: each segment or circle only tests the beams inside
the angle it subtends from the scanner, so the cost grows with what is visible rather than beams x segments.
`cast_rays_numpy` is the same exact test broadcast over all beams x all shapes; it is the reference the kernel
is checked against.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_TWO_PI = 2.0 * math.pi


@njit(cache=True)
def _hit_segment(px: float, py: float, qx: float, qy: float, dx: float, dy: float) -> float:
    """Distance along unit ray (dx, dy) from the origin to segment P-Q (coordinates relative to the origin)."""
    ex, ey = qx - px, qy - py
    denom = dx * ey - dy * ex
    if abs(denom) > 1e-14:
        t = (px * ey - py * ex) / denom
        u = (px * dy - py * dx) / denom
        if t >= 0.0 and -1e-12 <= u <= 1.0 + 1e-12:
            return t
        return math.inf
    if abs(px * dy - py * dx) > 1e-12:  # parallel, off the line
        return math.inf
    tp, tq = px * dx + py * dy, qx * dx + qy * dy  # collinear: first point of the segment ahead
    if tp * tq <= 0.0:
        return 0.0
    if tp < 0.0:
        return math.inf
    return min(tp, tq)


@njit(cache=True)
def _hit_circle(cx: float, cy: float, r: float, dx: float, dy: float) -> float:
    b = cx * dx + cy * dy
    disc = b * b - (cx * cx + cy * cy - r * r)
    if disc < 0.0:
        return math.inf
    sq = math.sqrt(disc)
    if b - sq >= 0.0:
        return b - sq
    if b + sq >= 0.0:
        return b + sq  # origin inside the circle: the exit point
    return math.inf


@njit(cache=True)
def _beam_span(lo: float, hi: float, inc: float, n: int, shift: float) -> tuple[int, int]:
    """Beam indices whose angle (relative to beam 0) may fall in [lo, hi] + shift; one beam of margin each side."""
    k0 = int(math.floor((lo + shift) / inc)) - 1
    k1 = int(math.ceil((hi + shift) / inc)) + 1
    return max(k0, 0), min(k1, n - 1)


@njit(cache=True)
def cast_rays(
    ox: float,
    oy: float,
    phi0: float,
    inc: float,
    dirx: np.ndarray,
    diry: np.ndarray,
    max_range: float,
    segs: np.ndarray,
    circles: np.ndarray,
    out: np.ndarray,
) -> None:
    """Fill out[k] with the distance along beam k (world direction (dirx[k], diry[k]), angle phi0 + k*inc),
    or inf when nothing lies within max_range."""
    n = out.shape[0]
    for k in range(n):
        out[k] = math.inf
    for j in range(segs.shape[0]):
        px, py = segs[j, 0] - ox, segs[j, 1] - oy
        qx, qy = segs[j, 2] - ox, segs[j, 3] - oy
        ex, ey = qx - px, qy - py
        l2 = ex * ex + ey * ey
        t = min(1.0, max(0.0, -(px * ex + py * ey) / l2))
        if math.hypot(px + t * ex, py + t * ey) > max_range:
            continue
        if abs(px * qy - py * qx) <= 1e-12 * l2:  # seen edge-on: only collinear beams can hit it
            k0, k1 = 0, n - 1
            for k in range(k0, k1 + 1):
                d = _hit_segment(px, py, qx, qy, dirx[k], diry[k])
                if d < out[k]:
                    out[k] = d
            continue
        a1 = (math.atan2(py, px) - phi0) % _TWO_PI
        a2 = (math.atan2(qy, qx) - phi0) % _TWO_PI
        lo, hi = min(a1, a2), max(a1, a2)
        if hi - lo > math.pi:
            lo, hi = hi, lo + _TWO_PI
        for shift in (0.0, -_TWO_PI):
            k0, k1 = _beam_span(lo, hi, inc, n, shift)
            for k in range(k0, k1 + 1):
                d = _hit_segment(px, py, qx, qy, dirx[k], diry[k])
                if d < out[k]:
                    out[k] = d
    for j in range(circles.shape[0]):
        cx, cy, r = circles[j, 0] - ox, circles[j, 1] - oy, circles[j, 2]
        dist = math.hypot(cx, cy)
        if dist - r > max_range:
            continue
        if dist <= r:
            lo, hi = 0.0, _TWO_PI
        else:
            half = math.asin(r / dist)
            ac = (math.atan2(cy, cx) - phi0) % _TWO_PI
            lo, hi = ac - half, ac + half
        for shift in (_TWO_PI, 0.0, -_TWO_PI):
            k0, k1 = _beam_span(lo, hi, inc, n, shift)
            for k in range(k0, k1 + 1):
                d = _hit_circle(cx, cy, r, dirx[k], diry[k])
                if d < out[k]:
                    out[k] = d
    for k in range(n):
        if out[k] > max_range:
            out[k] = math.inf


def cast_rays_numpy(
    ox: float, oy: float, angles: np.ndarray, max_range: float, segs: np.ndarray, circles: np.ndarray
) -> np.ndarray:
    """Reference: every beam against every shape with broadcast numpy arithmetic (world-frame beam angles)."""
    dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    best = np.full(angles.shape, np.inf)
    if len(segs):
        px, py = segs[:, 0] - ox, segs[:, 1] - oy
        ex, ey = segs[:, 2] - segs[:, 0], segs[:, 3] - segs[:, 1]
        denom = dx * ey - dy * ex
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (px * ey - py * ex) / denom
            u = (px * dy - py * dx) / denom
        hit = (np.abs(denom) > 1e-14) & (t >= 0) & (u >= -1e-12) & (u <= 1 + 1e-12)
        t_seg = np.where(hit, t, np.inf)
        # Collinear beams: the first point of the segment ahead of the scanner.
        on_line = (np.abs(denom) <= 1e-14) & (np.abs(px * dy - py * dx) <= 1e-12)
        tp, tq = px * dx + py * dy, (px + ex) * dx + (py + ey) * dy
        t_col = np.where(tp * tq <= 0, 0.0, np.where(np.minimum(tp, tq) >= 0, np.minimum(tp, tq), np.inf))
        t_seg = np.where(on_line, np.minimum(t_seg, t_col), t_seg)
        best = np.minimum(best, t_seg.min(axis=1))
    if len(circles):
        cx, cy, r = circles[:, 0] - ox, circles[:, 1] - oy, circles[:, 2]
        b = cx * dx + cy * dy
        disc = b * b - (cx * cx + cy * cy - r * r)
        sq = np.sqrt(np.maximum(disc, 0.0))
        t = np.where(b - sq >= 0, b - sq, np.where(b + sq >= 0, b + sq, np.inf))
        best = np.minimum(best, np.where(disc >= 0, t, np.inf).min(axis=1))
    return np.where(best > max_range, np.inf, best)
