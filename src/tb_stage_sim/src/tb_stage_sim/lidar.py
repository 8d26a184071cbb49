"""The LDS-01 as it appears on /scan: 360 beams from angle 0, counter-clockwise, with range noise and no-returns;
with `beams_spread`, an LDS-02, whose beam count changes from scan to scan."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
from numba import njit

from tb_stage_sim.config import LidarConfig
from tb_stage_sim.raycast import cast_rays
from tb_stage_sim.world import World


class Lidar:
    def __init__(self, config: LidarConfig):
        self.config = config
        self.angles = config.angle_min + config.angle_increment * np.arange(config.beams)
        self._cos = np.cos(self.angles)
        self._sin = np.sin(self.angles)
        self._dirx = np.empty(config.beams)
        self._diry = np.empty(config.beams)
        self._true = np.empty(config.beams)
        self.no_return_value = math.inf if config.no_return == "inf" else 0.0
        self._layouts: dict[int, Lidar] = {}  # beams_spread: one fixed-count LiDAR per count drawn

    def origin(self, x: float, y: float, th: float) -> tuple[float, float]:
        c, s = math.cos(th), math.sin(th)
        return (
            x + c * self.config.mount_x - s * self.config.mount_y,
            y + s * self.config.mount_x + c * self.config.mount_y,
        )

    def true_ranges(self, x: float, y: float, th: float, world: World) -> np.ndarray:
        """Exact distances from base_scan along each beam (inf beyond range_max); a view reused by the next call."""
        ox, oy = self.origin(x, y, th)
        _rotate(self._cos, self._sin, math.cos(th), math.sin(th), self._dirx, self._diry)
        cast_rays(
            ox,
            oy,
            th + self.config.angle_min,
            self.config.angle_increment,
            self._dirx,
            self._diry,
            self.config.range_max,
            world.segments,
            world.circles,
            self._true,
        )
        return self._true

    def measure(self, x: float, y: float, th: float, world: World, rng: np.random.Generator) -> np.ndarray:
        """One scan as float32 ranges; with noise on, each call draws exactly one normal per beam. With
        beams_spread, the scan's beam count comes first from `rng`, and the scan covers the circle at 2 pi / n."""
        cfg = self.config
        if cfg.beams_spread:
            n = int(rng.integers(cfg.beams - cfg.beams_spread, cfg.beams + cfg.beams_spread + 1))
            if n not in self._layouts:
                self._layouts[n] = Lidar(dataclasses.replace(cfg, beams=n, beams_spread=0))
            return self._layouts[n].measure(x, y, th, world, rng)
        ranges = self.true_ranges(x, y, th, world)
        noisy = cfg.noise_std > 0 or cfg.noise_rel > 0
        normals = rng.standard_normal(cfg.beams) if noisy else _NO_NOISE
        out = np.empty(cfg.beams, dtype=np.float32)
        _measure(
            ranges,
            normals,
            noisy,
            cfg.noise_std,
            cfg.noise_rel,
            cfg.noise_split,
            cfg.range_min,
            cfg.range_max,
            self.no_return_value,
            out,
        )
        return out


_NO_NOISE = np.zeros(1)


# One compiled pass each instead of a dozen numpy operations per scan; every operation is the one numpy's
# measure_numpy (test_lidar) does, in its order and precision, so a seed's scans are the same bits.
@njit(cache=True)
def _rotate(cos, sin, c, s, dirx, diry):  # pragma: no cover - compiled
    """The beams' world directions for a heading with cosine c and sine s."""
    for k in range(cos.shape[0]):
        dirx[k] = cos[k] * c - s * sin[k]
        diry[k] = cos[k] * s + c * sin[k]


@njit(cache=True)
def _measure(
    ranges, normals, noisy, noise_std, noise_rel, noise_split, range_min, range_max, no_return, out
):  # pragma: no cover
    """The exact ranges with the beams' noise (normals: one draw per beam), as float32; a beam that hits
    nothing, or whose noisy range falls outside [range_min, range_max], reads no_return."""
    for k in range(ranges.shape[0]):
        r = ranges[k]
        hit = math.isfinite(r)
        measured = r if hit else 0.0
        if noisy:
            if noise_split > 0:
                sigma = noise_std if measured < noise_split else noise_rel * measured
            else:
                sigma = noise_std + noise_rel * measured
            measured += normals[k] * sigma
        valid = hit and range_min <= measured <= range_max
        out[k] = np.float32(measured if valid else no_return)
