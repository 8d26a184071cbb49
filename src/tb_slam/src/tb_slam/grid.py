"""Fixed-bounds occupancy grids: GMapping's hit/visit counts, the published -1/0/100 form and the DWA's 0/1 form."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tb_slam.config import UNKNOWN_POLICIES
from tb_slam.kernels import HITS, VISITS

UNKNOWN, FREE, OCCUPIED = -1, 0, 100


@dataclass(frozen=True)
class GridSpec:
    """Cell (row j, column i) covers [ox + i res, ox + (i + 1) res) x [oy + j res, oy + (j + 1) res)."""

    origin_x: float
    origin_y: float
    resolution: float
    width: int
    height: int

    @classmethod
    def from_bounds(cls, xmin: float, ymin: float, xmax: float, ymax: float, resolution: float) -> GridSpec:
        width = int(np.ceil((xmax - xmin) / resolution - 1e-9))
        height = int(np.ceil((ymax - ymin) / resolution - 1e-9))
        return cls(xmin, ymin, resolution, width, height)

    def empty_cells(self, count: int | None = None) -> np.ndarray:
        shape = (self.height, self.width, 4)
        return np.zeros(shape if count is None else (count, *shape), dtype=np.float32)

    def cell_of(self, x: np.ndarray | float, y: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
        """(row, column) of world points; may lie outside the grid."""
        i = np.floor((np.asarray(x) - self.origin_x) / self.resolution).astype(np.int64)
        j = np.floor((np.asarray(y) - self.origin_y) / self.resolution).astype(np.int64)
        return j, i


def ternary(cells: np.ndarray, occ_thresh: float = 0.25) -> np.ndarray:
    """slam_gmapping's published values: -1 never seen, 100 where hits / visits > occ_thresh, else 0."""
    visits = cells[..., VISITS]
    with np.errstate(invalid="ignore", divide="ignore"):
        occ = np.where(visits > 0, cells[..., HITS] / np.maximum(visits, 1e-30), -1.0)
    out = np.full(visits.shape, FREE, dtype=np.int8)
    out[occ > occ_thresh] = OCCUPIED
    out[visits <= 0] = UNKNOWN
    return out


def binary(grid: np.ndarray, unknown: str = "free", occupied_threshold: int = 65) -> np.ndarray:
    """The paper's 0/1 map for the DWA (1 = occupied) from -1/0..100 values; `unknown` says what -1 cells are."""
    if unknown not in UNKNOWN_POLICIES:
        raise ValueError(f"unknown-cell policy: expected one of {UNKNOWN_POLICIES}, got {unknown!r}")
    grid = np.asarray(grid)
    out = (grid >= occupied_threshold).astype(np.uint8)
    if unknown == "occupied":
        out[grid < 0] = 1
    return out


def cells_from_grid(grid: np.ndarray, occupied_threshold: int = 65, free_threshold: int = 25) -> np.ndarray:
    """Counts that make a saved -1/0..100 map look to the matcher like a map it built: one sighting per known cell,
    a hit at the cell centre for occupied cells."""
    grid = np.asarray(grid)
    cells = np.zeros((*grid.shape, 4), dtype=np.float32)
    known = (grid >= 0) & ((grid <= free_threshold) | (grid >= occupied_threshold))
    cells[known, VISITS] = 1.0
    cells[grid >= occupied_threshold, HITS] = 1.0  # hit means stay 0: the cell centre
    return cells


def resample(grid: np.ndarray, spec: GridSpec, onto: GridSpec) -> np.ndarray:
    """The value of `grid` at each cell centre of `onto` (unknown outside `grid`), for comparing maps cell by cell."""
    cx = onto.origin_x + (np.arange(onto.width) + 0.5) * onto.resolution
    cy = onto.origin_y + (np.arange(onto.height) + 0.5) * onto.resolution
    jj, ii = spec.cell_of(*np.meshgrid(cx, cy))  # x varies along columns, y along rows
    out = np.full((onto.height, onto.width), UNKNOWN, dtype=np.int8)
    inside = (jj >= 0) & (jj < spec.height) & (ii >= 0) & (ii < spec.width)
    out[inside] = np.asarray(grid)[jj[inside], ii[inside]]
    return out
