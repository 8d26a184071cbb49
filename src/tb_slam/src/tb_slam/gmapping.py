"""A Rao-Blackwellized particle filter run the way GMapping's GridSlamProcessor runs it.

Every scan: each particle's pose is moved by the odometry increment with sampled noise. Once odometry has moved
`linear_update` or turned `angular_update` (or `temporal_update` seconds passed), an update runs: every particle is
hill-climbed against its own map, weighted by the scan log-likelihood at the kept pose, the particles are resampled
(systematic) only when the effective sample size falls below `resample_threshold` N, and the scan is registered into
every particle's map. The map and pose reported are the particle with the highest accumulated log-likelihood.

In localization mode the particles share one fixed map (a saved one) and nothing is registered.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tb_common.se2 import compose_array, inverse_array, wrap_array
from tb_slam import kernels
from tb_slam.config import SlamConfig
from tb_slam.grid import GridSpec, ternary
from tb_slam.motion import MotionModel
from tb_slam.resampling import entropy, neff, normalized, slot_assignment, systematic
from tb_slam.scan import Beams, prepare


@dataclass(frozen=True)
class UpdateReport:
    """What one filter update did (for logs, the entropy topic and benchmarks)."""

    time: float
    neff: float
    entropy: float
    resampled: bool
    best: int
    best_score: float
    best_matched: int
    match_failures: int  # particles whose match scored below minimum_score and kept the odometry pose


class GridSlam:
    def __init__(
        self,
        config: SlamConfig,
        sensor: tuple[float, float, float] = (0.0, 0.0, 0.0),
        seed: int = 0,
        static_map: tuple[np.ndarray, GridSpec] | None = None,
        initial_pose: tuple[float, float, float] | None = None,
        keep_trajectory: bool = True,
    ):
        """sensor: the laser's pose in the base frame. static_map: (cells, spec) for localization on a saved map,
        where initial_pose (map frame) is required."""
        self.config = config
        self.sensor = np.asarray(sensor, dtype=np.float64)
        self.rng = np.random.default_rng(seed)
        self.motion = MotionModel(config.srr, config.srt, config.str, config.stt)
        n = config.particles
        self.localizing = static_map is not None
        if static_map is not None:
            cells, self.spec = static_map
            if initial_pose is None:
                raise ValueError("localization on a saved map needs an initial pose in the map frame")
            self.maps = np.ascontiguousarray(cells, dtype=np.float32)[None]
            self.map_of = np.zeros(n, dtype=np.int64)
        else:
            self.spec = GridSpec.from_bounds(config.xmin, config.ymin, config.xmax, config.ymax, config.delta)
            self.maps = self.spec.empty_cells(n)
            self.map_of = np.arange(n, dtype=np.int64)
        self.initial_pose = None if initial_pose is None else np.asarray(initial_pose, dtype=np.float64)
        self.poses = np.zeros((n, 3))
        self.log_weights = np.zeros(n)
        self.weight_sums = np.zeros(n)
        self.odom: np.ndarray | None = None  # odometry pose at the last scan
        self.update_odom: np.ndarray | None = None  # odometry pose at the last update
        self._map_to_odom = np.zeros(3)
        self.linear_distance = 0.0
        self.angular_distance = 0.0
        self.last_update_time = -np.inf
        self.updates = 0
        self.scans = 0
        self.last_report: UpdateReport | None = None
        # Trajectory tree: per update, each slot's pose, the slot of the previous update it descends from, and
        # the time and odometry of that update. The best particle's path is found by walking it backwards.
        # every update's particles and parents, for best_trajectory(): ~1 kB per update, so a long-running node
        # (which never asks for it) keeps none
        self.keep_trajectory = keep_trajectory
        self._tree: list[tuple[np.ndarray, np.ndarray, float, np.ndarray]] = []

    # --- checkpoints -----------------------------------------------------------------------------------------------
    def state_dict(self) -> dict:
        """A localizing filter's state (particles, weights, odometry, counters, its random stream) as plain lists and
        numbers, which a checkpoint loads with weights_only: continued from it, the filter updates as it would have.
        The trajectory tree is not kept; a mapping filter's maps are not checkpointed (ValueError)."""
        if not self.localizing:
            raise ValueError(
                "GridSlam.state_dict: only a localizing filter is checkpointed (a mapping one's maps are not)"
            )
        arrays = {k: getattr(self, k) for k in ("poses", "log_weights", "weight_sums", "odom", "update_odom")}
        state: dict = {k: None if v is None else v.tolist() for k, v in arrays.items()}
        state["map_to_odom"] = self._map_to_odom.tolist()
        state["counters"] = [
            self.linear_distance,
            self.angular_distance,
            self.last_update_time,
            self.updates,
            self.scans,
        ]
        state["rng"] = self.rng.bit_generator.state
        return state

    def load_state_dict(self, state: dict) -> None:
        n = self.config.particles
        shapes = {"poses": (n, 3), "log_weights": (n,), "weight_sums": (n,), "odom": (3,), "update_odom": (3,)}

        def array(key: str, shape: tuple[int, ...]) -> np.ndarray:
            if key not in state:
                raise ValueError(f"slam state: missing '{key}'")
            value = np.asarray(state[key], dtype=np.float64)
            if value.shape != shape or not np.all(np.isfinite(value) | (key == "counters")):
                raise ValueError(f"slam state: '{key}' expected finite values of shape {shape}, got {value.shape}")
            return value

        def optional(key: str) -> np.ndarray | None:  # the odometry is unknown before the first scan
            return None if key in state and state[key] is None else array(key, (3,))

        loaded = {key: array(key, shape) for key, shape in shapes.items() if key not in ("odom", "update_odom")}
        odom, update_odom = optional("odom"), optional("update_odom")
        map_to_odom, counters = array("map_to_odom", (3,)), array("counters", (5,))
        self.poses, self.log_weights, self.weight_sums = loaded["poses"], loaded["log_weights"], loaded["weight_sums"]
        self.odom, self.update_odom, self._map_to_odom = odom, update_odom, map_to_odom
        linear, angular, last, updates, scans = counters.tolist()
        self.linear_distance, self.angular_distance, self.last_update_time = linear, angular, last
        self.updates, self.scans = int(updates), int(scans)
        self.rng.bit_generator.state = state["rng"]

    # --- results ---------------------------------------------------------------------------------------------------
    @property
    def best(self) -> int:
        return int(np.argmax(self.weight_sums))

    @property
    def pose(self) -> np.ndarray:
        """The best particle's base pose in the map frame."""
        return self.poses[self.best].copy()

    def map_to_odom(self) -> np.ndarray:
        """map -> odom from the best particle at the last update (identity before the first scan). Between updates
        the particles keep moving with sampled noise, so this is fixed at update time, as GMapping does."""
        return self._map_to_odom.copy()

    def best_trajectory(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(times, poses, odometry) at every update along the best particle's ancestry: the path its map was built
        from, which later updates may have corrected (unlike the pose reported at the time). Needs keep_trajectory."""
        if not self.keep_trajectory:
            raise ValueError("best_trajectory: this filter was made with keep_trajectory=False")
        k = self.best
        times, poses, odoms = [], [], []
        for slot_poses, parents, time, odom in reversed(self._tree):
            times.append(time)
            poses.append(slot_poses[k])
            odoms.append(odom)
            k = int(parents[k])
        return np.array(times[::-1]), np.array(poses[::-1]), np.array(odoms[::-1])

    def occupancy(self) -> np.ndarray:
        """The best particle's map as -1/0/100 (row = y)."""
        return ternary(self.maps[self.map_of[self.best]], self.config.occ_thresh)

    def beams(self, ranges, angle_min: float, angle_increment: float, range_min: float, range_max: float) -> Beams:
        """A scan's beams with GMapping's range limit: max_range, or the scan's range_max - 0.01 when unset, so
        no-return beams reported as range_max are dropped rather than drawn as walls."""
        limit = self.config.max_range if self.config.max_range > 0 else range_max - 0.01
        return prepare(ranges, angle_min, angle_increment, range_min, limit)

    # --- the filter ------------------------------------------------------------------------------------------------
    def process(self, odom: tuple[float, float, float] | np.ndarray, time: float, beams: Beams) -> bool:
        """One scan with the odometry pose at its time. Returns True when a filter update ran."""
        odom = np.asarray(odom, dtype=np.float64)
        if not np.all(np.isfinite(odom)) or not np.isfinite(time):
            raise ValueError(f"odometry pose and time must be finite, got {odom.tolist()} at {time}")
        cfg = self.config
        self.scans += 1
        if self.odom is None:
            return self._first_scan(odom, time, beams)
        self.poses = self.motion.sample(self.poses, odom, self.odom, self.rng)
        move = odom - self.odom
        self.linear_distance += float(np.hypot(move[0], move[1]))
        self.angular_distance += float(abs(wrap_array(move[2])))
        self.odom = odom
        due = (
            self.linear_distance >= cfg.linear_update
            or self.angular_distance >= cfg.angular_update
            or (cfg.temporal_update >= 0 and time - self.last_update_time > cfg.temporal_update)
        )
        if not due:
            return False
        self._update(odom, time, beams)
        return True

    def _first_scan(self, odom: np.ndarray, time: float, beams: Beams) -> bool:
        """GMapping starts the map frame at the first odometry pose; on a saved map the particles start spread
        around the given initial pose."""
        n = self.config.particles
        if self.localizing:
            spread = np.array([self.config.initial_spread_xy] * 2 + [self.config.initial_spread_yaw])
            self.poses = self.initial_pose + self.rng.normal(0.0, 1.0, (n, 3)) * spread
            self.poses[0] = self.initial_pose
            self.poses[:, 2] = wrap_array(self.poses[:, 2])
        else:
            self.poses = np.repeat(odom[None], n, axis=0)
        self.odom = self.update_odom = odom
        self.last_update_time = time
        if self.localizing:
            self._update(odom, time, beams)
        else:
            if self.keep_trajectory:
                self._tree.append((self.poses.copy(), np.arange(n), time, odom))
            self._register(beams)
            self.updates += 1
            self._map_to_odom = compose_array(self.poses[self.best], inverse_array(odom))
        return True

    def _update(self, odom: np.ndarray, time: float, beams: Beams) -> None:
        cfg = self.config
        poses, scores, likes, matched = kernels.match_particles(
            self.maps,
            self.map_of,
            self.poses,
            self.sensor,
            *self._scan_args(beams),
            cfg.lskip + 1,
            cfg.kernel_size,
            cfg.sigma,
            cfg.lsigma,
            cfg.lstep,
            cfg.astep,
            cfg.iterations,
            cfg.minimum_score,
        )
        poses[:, 2] = wrap_array(poses[:, 2])
        self.poses = poses
        self.log_weights += likes
        self.weight_sums += likes
        weights = normalized(self.log_weights, cfg.ogain)
        n_eff = neff(weights)
        best_before = int(np.argmax(self.weight_sums))
        report_entropy = entropy(weights)
        resampled = n_eff < cfg.resample_threshold * cfg.particles
        parent = self._resample(weights) if resampled else np.arange(cfg.particles)
        if self.keep_trajectory:
            self._tree.append((self.poses.copy(), parent, time, odom))
        if not self.localizing:
            self._register(beams)
        self.linear_distance = self.angular_distance = 0.0
        self.last_update_time = time
        self.update_odom = odom
        self.updates += 1
        self._map_to_odom = compose_array(self.poses[self.best], inverse_array(odom))
        self.last_report = UpdateReport(
            time,
            n_eff,
            report_entropy,
            resampled,
            self.best,
            float(scores[best_before]),
            int(matched[best_before]),
            int(np.count_nonzero(scores <= cfg.minimum_score)),
        )

    def _resample(self, weights: np.ndarray) -> np.ndarray:
        parent, copies = slot_assignment(systematic(weights, self.rng))
        if not self.localizing:
            for src, dst in copies:
                self.maps[dst] = self.maps[src]
        self.poses = self.poses[parent]
        self.weight_sums = self.weight_sums[parent]
        self.log_weights = np.zeros_like(self.log_weights)
        return parent

    def _register(self, beams: Beams) -> None:
        kernels.register_particles(self.maps, self.poses, self.sensor, *self._scan_args(beams), self.config.free_margin)

    def _scan_args(self, beams: Beams) -> tuple:
        """The grid and the scan, in the order every kernel takes them."""
        spec = self.spec
        return (
            spec.origin_x,
            spec.origin_y,
            spec.resolution,
            beams.ranges,
            beams.cos,
            beams.sin,
            self.config.max_urange,
        )
