"""Compile the numba kernels into the cache ahead of time (tools/build.sh runs this).

A node that compiles on its first scan misses the scans of those seconds; in realtime the robot has moved on by
then and localization starts from a stale pose. Compiled once here, every node loads them from NUMBA_CACHE_DIR.
"""

from __future__ import annotations

import math
import time

import numpy as np

from tb_slam.config import SlamConfig
from tb_slam.gmapping import GridSlam
from tb_slam.grid import GridSpec, cells_from_grid


def main() -> None:
    started = time.monotonic()
    config = SlamConfig(particles=2, xmin=-1.0, ymin=-1.0, xmax=1.0, ymax=1.0, temporal_update=0.0)
    angles = np.linspace(0.0, 2 * math.pi, 360, endpoint=False)
    ranges = np.full(360, 0.8)  # a round room around the origin

    def run(slam: GridSlam) -> None:
        for k in range(3):
            beams = slam.beams(ranges, 0.0, angles[1], 0.12, 3.5)
            slam.process((0.3 * k, 0.0, 0.0), float(k), beams)

    run(GridSlam(config, sensor=(0.0, 0.0, 0.0), seed=0))
    grid = np.zeros((40, 40), dtype=np.int8)
    grid[0, :] = grid[-1, :] = grid[:, 0] = grid[:, -1] = 100
    spec = GridSpec(-1.0, -1.0, 0.05, 40, 40)
    run(
        GridSlam(
            config, sensor=(0.0, 0.0, 0.0), seed=0, static_map=(cells_from_grid(grid), spec), initial_pose=(0, 0, 0)
        )
    )
    print(f"tb_slam: numba kernels ready in {time.monotonic() - started:.1f} s")


if __name__ == "__main__":
    main()
