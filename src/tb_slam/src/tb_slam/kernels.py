"""Compiled inner loops of the filter: GMapping's scan registration, scan score/likelihood and hill-climbing matcher.

A map is a float32 array [row = y, col = x, 4] holding per cell GMapping's PointAccumulator: visits, hits, and the sum
of the hit points' offsets from the cell centre (x, y), whose mean is the sub-cell wall position the matcher aligns to.
Scans arrive sanitised: `ranges[b] == 0` marks a beam to skip; the beam directions come as cos/sin in the laser frame
so no trigonometry is repeated per candidate pose.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

VISITS, HITS, SUM_X, SUM_Y = 0, 1, 2, 3
FULLNESS = 0.1  # GMapping's m_fullnessThreshold: a cell counts as a wall above this hit ratio
_SQRT2 = math.sqrt(2.0)


@njit(cache=True)
def laser_pose(x: float, y: float, th: float, sx: float, sy: float, sth: float) -> tuple[float, float, float]:
    c, s = math.cos(th), math.sin(th)
    return x + c * sx - s * sy, y + s * sx + c * sy, th + sth


@njit(cache=True)
def _occupancy(cells: np.ndarray, j: int, i: int) -> float:
    v = cells[j, i, VISITS]
    return cells[j, i, HITS] / v if v > 0.0 else -1.0


@njit(cache=True)
def match_beams(
    cells: np.ndarray,
    ox: float,
    oy: float,
    res: float,
    lx: float,
    ly: float,
    lth: float,
    ranges: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    max_urange: float,
    step: int,
    kernel: int,
    sigma: float,
    lsigma: float,
) -> tuple[float, float, int]:
    """(score, log-likelihood, matched beams) of a scan taken from laser pose (lx, ly, lth).

    For each beam, the (2 kernel + 1)^2 cells around the endpoint are searched for a wall cell whose neighbour one
    cell back along the beam is not a wall; the closest such cell's mean hit point is the correspondence."""
    h, w = cells.shape[0], cells.shape[1]
    inv = 1.0 / res
    cl, sl = math.cos(lth), math.sin(lth)
    back = res * _SQRT2
    null_likelihood = -0.5 / lsigma
    score = 0.0
    likelihood = 0.0
    matched = 0
    for b in range(0, ranges.shape[0], step):
        r = ranges[b]
        if not (r > 0.0 and r < max_urange):
            continue
        ca = cl * cos_a[b] - sl * sin_a[b]
        sa = sl * cos_a[b] + cl * sin_a[b]
        hx, hy = lx + r * ca, ly + r * sa
        hi = int(math.floor((hx - ox) * inv))
        hj = int(math.floor((hy - oy) * inv))
        fi = int(math.floor((hx - back * ca - ox) * inv)) - hi
        fj = int(math.floor((hy - back * sa - oy) * inv)) - hj
        best = 1e300
        for dj in range(-kernel, kernel + 1):
            for di in range(-kernel, kernel + 1):
                ci, cj = hi + di, hj + dj
                pi, pj = ci + fi, cj + fj
                if ci < 0 or cj < 0 or ci >= w or cj >= h or pi < 0 or pj < 0 or pi >= w or pj >= h:
                    continue
                if _occupancy(cells, cj, ci) <= FULLNESS or _occupancy(cells, pj, pi) >= FULLNESS:
                    continue
                n = cells[cj, ci, HITS]
                mx = ox + (ci + 0.5) * res + cells[cj, ci, SUM_X] / n
                my = oy + (cj + 0.5) * res + cells[cj, ci, SUM_Y] / n
                d2 = (mx - hx) * (mx - hx) + (my - hy) * (my - hy)
                if d2 < best:
                    best = d2
        if best < 1e300:
            score += math.exp(-best / sigma)
            likelihood += -best / lsigma
            matched += 1
        else:
            likelihood += null_likelihood
    return score, likelihood, matched


@njit(cache=True)
def optimize(
    cells: np.ndarray,
    ox: float,
    oy: float,
    res: float,
    pose: np.ndarray,
    sensor: np.ndarray,
    ranges: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    max_urange: float,
    step: int,
    kernel: int,
    sigma: float,
    lsigma: float,
    lstep: float,
    astep: float,
    iterations: int,
) -> tuple[float, float, float, float]:
    """GMapping's ScanMatcher::optimize: greedy moves of +-lstep in map x and y and +-astep in yaw, both halved
    whenever no move improves the score, until `iterations` halvings found nothing better.
    Returns (x, y, yaw, score)."""
    x, y, th = pose[0], pose[1], pose[2]
    lx, ly, lth = laser_pose(x, y, th, sensor[0], sensor[1], sensor[2])
    current = match_beams(
        cells, ox, oy, res, lx, ly, lth, ranges, cos_a, sin_a, max_urange, step, kernel, sigma, lsigma
    )[0]
    best = -1.0
    ld, ad = lstep, astep
    refinement = 0
    while True:
        if best >= current:
            refinement += 1
            ld *= 0.5
            ad *= 0.5
        best = current
        bx, by, bth = x, y, th
        for move in range(6):
            cx, cy, cth = x, y, th
            if move == 0:
                cx += ld
            elif move == 1:
                cx -= ld
            elif move == 2:
                cy -= ld
            elif move == 3:
                cy += ld
            elif move == 4:
                cth += ad
            else:
                cth -= ad
            lx, ly, lth = laser_pose(cx, cy, cth, sensor[0], sensor[1], sensor[2])
            s = match_beams(
                cells, ox, oy, res, lx, ly, lth, ranges, cos_a, sin_a, max_urange, step, kernel, sigma, lsigma
            )[0]
            if s > current:
                current = s
                bx, by, bth = cx, cy, cth
        x, y, th = bx, by, bth
        if not (current > best or refinement < iterations):
            break
    return x, y, th, best


@njit(cache=True, parallel=True)
def match_particles(
    maps: np.ndarray,
    map_of: np.ndarray,
    poses: np.ndarray,
    sensor: np.ndarray,
    ox: float,
    oy: float,
    res: float,
    ranges: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    max_urange: float,
    step: int,
    kernel: int,
    sigma: float,
    lsigma: float,
    lstep: float,
    astep: float,
    iterations: int,
    minimum_score: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """GridSlamProcessor::scanMatch for every particle, each against its own map (maps[map_of[k]]): the refined pose
    replaces the sampled one when its score beats `minimum_score`; the log-likelihood is taken at the kept pose.
    Returns (poses, scores, log-likelihoods, matched beams)."""
    n = poses.shape[0]
    out = poses.copy()
    scores = np.zeros(n)
    likes = np.zeros(n)
    matched = np.zeros(n, dtype=np.int64)
    for k in prange(n):
        cells = maps[map_of[k]]
        x, y, th, s = optimize(
            cells,
            ox,
            oy,
            res,
            poses[k],
            sensor,
            ranges,
            cos_a,
            sin_a,
            max_urange,
            step,
            kernel,
            sigma,
            lsigma,
            lstep,
            astep,
            iterations,
        )
        scores[k] = s
        if s > minimum_score:
            out[k, 0], out[k, 1], out[k, 2] = x, y, th
        lx, ly, lth = laser_pose(out[k, 0], out[k, 1], out[k, 2], sensor[0], sensor[1], sensor[2])
        _, likes[k], matched[k] = match_beams(
            cells, ox, oy, res, lx, ly, lth, ranges, cos_a, sin_a, max_urange, step, kernel, sigma, lsigma
        )
    return out, scores, likes, matched


@njit(cache=True)
def register_scan(
    cells: np.ndarray,
    ox: float,
    oy: float,
    res: float,
    lx: float,
    ly: float,
    lth: float,
    ranges: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    max_urange: float,
    free_margin: float = 0.0,
) -> None:
    """ScanMatcher::registerScan: every cell a beam crosses gets a visit; its endpoint cell gets a hit (and the hit
    point) if the beam is shorter than max_urange, otherwise the beam is cut there and only clears.

    free_margin > 0 (not GMapping): a returning beam does not visit the cells whose centre lies within that distance
    of its endpoint. A return read a little long (range noise) passes the face cell of the wall it hit; counted as a
    visit without a hit, that cell drifts toward free."""
    h, w = cells.shape[0], cells.shape[1]
    inv = 1.0 / res
    cl, sl = math.cos(lth), math.sin(lth)
    i0 = int(math.floor((lx - ox) * inv))
    j0 = int(math.floor((ly - oy) * inv))
    for b in range(ranges.shape[0]):
        r = ranges[b]
        if not r > 0.0:
            continue
        hit = r < max_urange
        if not hit:
            r = max_urange
        ca = cl * cos_a[b] - sl * sin_a[b]
        sa = sl * cos_a[b] + cl * sin_a[b]
        hx, hy = lx + r * ca, ly + r * sa
        i1 = int(math.floor((hx - ox) * inv))
        j1 = int(math.floor((hy - oy) * inv))
        # Bresenham from the laser cell to the endpoint cell; the endpoint itself is handled below.
        di, dj = abs(i1 - i0), -abs(j1 - j0)
        si = 1 if i0 < i1 else -1
        sj = 1 if j0 < j1 else -1
        err = di + dj
        i, j = i0, j0
        margin2 = free_margin * free_margin if hit else -1.0
        while i != i1 or j != j1:
            if 0 <= i < w and 0 <= j < h:
                cx, cy = ox + (i + 0.5) * res - hx, oy + (j + 0.5) * res - hy
                if cx * cx + cy * cy > margin2:
                    cells[j, i, VISITS] += 1.0
            e2 = 2 * err
            if e2 >= dj:
                err += dj
                i += si
            if e2 <= di:
                err += di
                j += sj
        if hit and 0 <= i1 < w and 0 <= j1 < h:
            cells[j1, i1, VISITS] += 1.0
            cells[j1, i1, HITS] += 1.0
            cells[j1, i1, SUM_X] += hx - (ox + (i1 + 0.5) * res)
            cells[j1, i1, SUM_Y] += hy - (oy + (j1 + 0.5) * res)


@njit(cache=True, parallel=True)
def register_particles(
    maps: np.ndarray,
    poses: np.ndarray,
    sensor: np.ndarray,
    ox: float,
    oy: float,
    res: float,
    ranges: np.ndarray,
    cos_a: np.ndarray,
    sin_a: np.ndarray,
    max_urange: float,
    free_margin: float = 0.0,
) -> None:
    """Register the scan into every particle's map (maps[k] belongs to poses[k])."""
    for k in prange(poses.shape[0]):
        lx, ly, lth = laser_pose(poses[k, 0], poses[k, 1], poses[k, 2], sensor[0], sensor[1], sensor[2])
        register_scan(maps[k], ox, oy, res, lx, ly, lth, ranges, cos_a, sin_a, max_urange, free_margin)
