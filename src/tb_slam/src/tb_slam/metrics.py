"""How good a map and a trajectory are: wall precision/recall at a cell tolerance, ground-truth walls marked free,
absolute trajectory error, and Kümmerle et al. (2009)'s relative-pose (relations) error."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tb_common.se2 import compose_array, relative_array, wrap_array
from tb_slam.grid import FREE, OCCUPIED


def _dilate(mask: np.ndarray, cells: int) -> np.ndarray:
    out = mask.copy()
    h, w = mask.shape
    for dj in range(-cells, cells + 1):
        for di in range(-cells, cells + 1):
            shifted = np.zeros_like(mask)
            shifted[max(dj, 0) : h + min(dj, 0), max(di, 0) : w + min(di, 0)] = mask[
                max(-dj, 0) : h + min(-dj, 0), max(-di, 0) : w + min(-di, 0)
            ]
            out |= shifted
    return out


def reachable(free: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """4-connected flood fill of free cells from start (row, column)."""
    seen = np.zeros_like(free, dtype=bool)
    if not free[start]:
        raise ValueError(f"reachable: start cell {start} is not free")
    stack = [start]
    seen[start] = True
    h, w = free.shape
    while stack:
        j, i = stack.pop()
        for nj, ni in ((j + 1, i), (j - 1, i), (j, i + 1), (j, i - 1)):
            if 0 <= nj < h and 0 <= ni < w and free[nj, ni] and not seen[nj, ni]:
                seen[nj, ni] = True
                stack.append((nj, ni))
    return seen


def visible_walls(truth: np.ndarray, start: tuple[int, int]) -> np.ndarray:
    """Ground-truth occupied cells that border the free space reachable from start: the walls a robot can see
    (not the inside of solid boxes, not the outer faces of the outer walls)."""
    occupied = truth == OCCUPIED
    space = reachable(~occupied, start)
    return occupied & _dilate(space, 1)


@dataclass(frozen=True)
class MapScore:
    precision: float  # estimated wall cells within `tolerance` cells of a ground-truth wall
    recall: float  # visible ground-truth wall cells within `tolerance` cells of an estimated wall
    f1: float
    false_free: float  # visible ground-truth wall cells the estimate marks free, cell by cell
    wall_gaps: float  # of those, the ones with no estimated wall within `tolerance` cells: a hole a planner could use
    coverage: float  # reachable ground-truth free cells the estimate has seen


def score_map(
    estimate: np.ndarray,
    truth: np.ndarray,
    start: tuple[int, int],
    tolerance: int = 1,
    core: np.ndarray | None = None,
) -> MapScore:
    """Both grids -1/0/100 on the same cells (row = y). start: a free cell of the robot's space (row, column).
    core: the cells geometry certainly occupies (tb_stage_sim.raster.rasterize with core < 1), on which false_free
    is counted; by default `truth`."""
    core = truth if core is None else core
    for name, grid in (("estimate", estimate), ("core", core)):
        if grid.shape != truth.shape:
            raise ValueError(f"score_map: {name} grid {grid.shape} differs in shape from the truth {truth.shape}")
    walls = visible_walls(truth, start)
    core_walls = walls & (core == OCCUPIED)
    est_walls = estimate == OCCUPIED
    true_walls = truth == OCCUPIED
    near_truth = _dilate(true_walls, tolerance)
    near_estimate = _dilate(est_walls, tolerance)
    precision = float(np.mean(near_truth[est_walls])) if est_walls.any() else 0.0
    recall = float(np.mean(near_estimate[walls])) if walls.any() else 0.0
    f1 = 2 * precision * recall / (precision + recall) if precision + recall > 0 else 0.0
    marked_free = estimate[core_walls] == FREE
    false_free = float(np.mean(marked_free)) if core_walls.any() else 0.0
    gaps = float(np.mean(marked_free & ~near_estimate[core_walls])) if core_walls.any() else 0.0
    space = reachable(~true_walls, start) & ~true_walls
    coverage = float(np.mean(estimate[space] >= 0)) if space.any() else 0.0
    return MapScore(precision, recall, f1, false_free, gaps, coverage)


def along_odometry(
    key_times: np.ndarray, key_poses: np.ndarray, key_odom: np.ndarray, times: np.ndarray, odom: np.ndarray
) -> np.ndarray:
    """Poses at `times`: each from the latest key pose at or before it, moved by the odometry since (GMapping
    corrects the pose only at updates; in between, odometry carries it)."""
    k = np.clip(np.searchsorted(key_times, times, side="right") - 1, 0, len(key_times) - 1)
    return compose_array(key_poses[k], relative_array(key_odom[k], odom))


def ate(estimate: np.ndarray, truth: np.ndarray) -> float:
    """RMS of position error, no alignment (both trajectories share a frame)."""
    d = np.asarray(estimate)[:, :2] - np.asarray(truth)[:, :2]
    return float(np.sqrt(np.mean(np.sum(d * d, axis=1))))


@dataclass(frozen=True)
class RelationStats:
    count: int
    translation_mean: float  # m, mean over relations of |t error|
    translation_std: float
    translation_sq_mean: float  # m^2
    rotation_mean: float  # rad
    rotation_std: float
    rotation_sq_mean: float  # rad^2


def load_relations(path: str) -> np.ndarray:
    """A Freiburg `.relations` file: rows `t1 t2 x y z roll pitch yaw`, the pose of t2 seen from t1."""
    rows = []
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if not parts or parts[0].startswith("#"):
                continue
            if len(parts) != 8:
                raise ValueError(f"{path}:{n}: expected 8 fields (t1 t2 x y z roll pitch yaw), got {len(parts)}")
            try:
                rows.append([float(p) for p in parts])
            except ValueError as exc:
                raise ValueError(f"{path}:{n}: {exc}") from None
    if not rows:
        raise ValueError(f"{path}: no relations")
    r = np.array(rows)
    return np.stack([r[:, 0], r[:, 1], r[:, 2], r[:, 3], r[:, 7]], axis=1)


def relations_error(
    times: np.ndarray, poses: np.ndarray, relations: np.ndarray, tolerance: float = 1e-3
) -> RelationStats:
    """Kümmerle et al. 2009: for each relation (t1, t2, dx, dy, dyaw), the error between the ground-truth relative
    pose and the estimate's relative pose between the poses at t1 and t2 (matched within `tolerance` seconds)."""
    times = np.asarray(times, dtype=np.float64)
    order = np.argsort(times)
    times, poses = times[order], np.asarray(poses)[order]

    def index(t: np.ndarray) -> np.ndarray:
        k = np.clip(np.searchsorted(times, t), 1, len(times) - 1)
        k = np.where(np.abs(times[k - 1] - t) < np.abs(times[k] - t), k - 1, k)
        missing = np.abs(times[k] - t) > tolerance
        if missing.any():
            raise ValueError(
                f"relations: {int(missing.sum())} relation time(s) have no pose within {tolerance} s, "
                f"e.g. {t[missing][0]:.5f}"
            )
        return k

    a, b = poses[index(relations[:, 0])], poses[index(relations[:, 1])]
    est = relative_array(a, b)
    err = relative_array(relations[:, 2:5], est)
    trans = np.hypot(err[:, 0], err[:, 1])
    rot = np.abs(wrap_array(err[:, 2]))
    return RelationStats(
        len(relations),
        float(trans.mean()),
        float(trans.std()),
        float(np.mean(trans**2)),
        float(rot.mean()),
        float(rot.std()),
        float(np.mean(rot**2)),
    )
