"""Typed SLAM configuration. Defaults are TurtleBot3's gmapping_params.yaml except where docs/method.md says why not."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from tb_common.config import ConfigError, constraint, from_dict, non_negative, positive, unit_interval


@dataclass(frozen=True)
class SlamConfig:
    # Filter
    particles: int = field(default=30, metadata=constraint(positive, "a positive integer"))
    resample_threshold: float = field(
        default=0.5, metadata=constraint(unit_interval, "in [0, 1] (fraction of particles)")
    )
    ogain: float = field(default=3.0, metadata=constraint(positive, "> 0"))
    # Update gating: an update runs once odometry has moved this far / turned this much / this much time passed.
    linear_update: float = field(default=1.0, metadata=constraint(non_negative, ">= 0 (m)"))
    angular_update: float = field(default=0.2, metadata=constraint(non_negative, ">= 0 (rad)"))
    temporal_update: float = 0.5  # s; negative disables, as in GMapping
    # Motion model (GMapping's code semantics: srt translation -> rotation, str rotation -> translation)
    srr: float = field(default=0.1, metadata=constraint(non_negative, ">= 0"))
    srt: float = field(default=0.2, metadata=constraint(non_negative, ">= 0"))
    str: float = field(default=0.1, metadata=constraint(non_negative, ">= 0"))
    stt: float = field(default=0.2, metadata=constraint(non_negative, ">= 0"))
    # Scan matcher
    max_range: float = field(default=0.0, metadata=constraint(non_negative, ">= 0 (m; 0: the scan's range_max - 0.01)"))
    max_urange: float = field(default=3.0, metadata=constraint(positive, "> 0 (m)"))
    sigma: float = field(default=0.05, metadata=constraint(positive, "> 0 (m^2)"))
    kernel_size: int = field(default=1, metadata=constraint(non_negative, "an integer >= 0 (cells)"))
    lstep: float = field(default=0.05, metadata=constraint(positive, "> 0 (m)"))
    astep: float = field(default=0.05, metadata=constraint(positive, "> 0 (rad)"))
    iterations: int = field(default=5, metadata=constraint(non_negative, "an integer >= 0"))
    lsigma: float = field(default=0.075, metadata=constraint(positive, "> 0 (m^2)"))
    lskip: int = field(default=0, metadata=constraint(non_negative, "an integer >= 0"))
    minimum_score: float = field(default=50.0, metadata=constraint(non_negative, ">= 0"))
    # Map: fixed bounds, never resized (a moving origin breaks planners)
    xmin: float = -10.0
    ymin: float = -10.0
    xmax: float = 10.0
    ymax: float = 10.0
    delta: float = field(default=0.05, metadata=constraint(positive, "> 0 (m per cell)"))
    occ_thresh: float = field(default=0.05, metadata=constraint(unit_interval, "in [0, 1]"))  # slam_gmapping: 0.25
    # Not GMapping: cells this close to a return's endpoint are not cleared by it (0: GMapping's registration)
    free_margin: float = field(default=0.05, metadata=constraint(non_negative, ">= 0 (m)"))
    # Localization on a saved map: spread of the initial particle cloud around the initial pose
    initial_spread_xy: float = field(default=0.05, metadata=constraint(non_negative, ">= 0 (m)"))
    initial_spread_yaw: float = field(default=0.05, metadata=constraint(non_negative, ">= 0 (rad)"))

    def __post_init__(self) -> None:
        if not (self.xmax > self.xmin and self.ymax > self.ymin):
            raise ConfigError(
                f"slam config: map bounds need xmax > xmin and ymax > ymin, got x [{self.xmin}, {self.xmax}], "
                f"y [{self.ymin}, {self.ymax}]"
            )


# slam_gmapping's parameter names, so a gmapping_params.yaml can be loaded as it is.
GMAPPING_NAMES = {
    "resampleThreshold": "resample_threshold",
    "linearUpdate": "linear_update",
    "angularUpdate": "angular_update",
    "temporalUpdate": "temporal_update",
    "maxRange": "max_range",
    "maxUrange": "max_urange",
    "kernelSize": "kernel_size",
    "minimumScore": "minimum_score",
}
# gmapping parameters that are ROS-side or have no effect on the filter as GMapping runs it.
GMAPPING_IGNORED = {
    "map_update_interval",
    "base_frame",
    "odom_frame",
    "map_frame",
    "llsamplerange",
    "llsamplestep",
    "lasamplerange",
    "lasamplestep",
    "transform_publish_period",
    "tf_delay",
    "throttle_scans",
}


def _our_names(data: Any, source: str, prefix: str = "") -> dict[str, Any]:
    """slam_gmapping's names turned into ours, its ROS-side and ineffective parameters dropped."""
    if data is None:
        return {}
    if not isinstance(data, dict):
        where = f"field '{prefix[:-1]}': " if prefix else ""
        raise ConfigError(f"{source}: {where}expected a mapping, got {data!r}")
    renamed: dict[str, Any] = {}
    for key, value in data.items():
        if key in GMAPPING_IGNORED:
            continue
        name = GMAPPING_NAMES.get(key, key)
        if name in renamed:
            raise ConfigError(f"{source}: field '{prefix}{name}' given twice (as '{key}' and under another name)")
        renamed[name] = value
    return renamed


def slam_config(data: dict[str, Any] | None, source: str = "slam config") -> SlamConfig:
    """Build a SlamConfig from our names or slam_gmapping's (e.g. TurtleBot3's gmapping_params.yaml)."""
    return from_dict(SlamConfig, _our_names(data, source), source=source)


MODES = ("mapping", "localization")
# What the -1 (unknown) cells of a map become in the DWA's 0/1 grid (tb_slam.grid.binary); here, not in grid, so that
# loading a config does not import the numba kernels.
UNKNOWN_POLICIES = ("free", "occupied")


def _list_default(*values: float) -> Callable[[], Any]:
    """The default_factory of a tuple field that is given as a list: the default's type is the one from_dict accepts,
    and YAML and the parameter server give lists; __post_init__ makes the tuple the field is typed as."""
    return lambda: list(values)


def _finite_pose(value: Any) -> bool:
    return (
        isinstance(value, list | tuple)
        and len(value) == 3
        and all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in value)
    )


@dataclass(frozen=True)
class SlamNodeConfig:
    """slam_node's private parameters (~name), slam_gmapping's names for the ROS side. config/ros.yaml ships these
    defaults, config/slam.yaml the filter's (loaded into ~slam)."""

    mode: str = field(default="mapping", metadata=constraint(lambda m: m in MODES, f"one of {MODES}"))
    slam: SlamConfig = field(default_factory=SlamConfig)
    map_frame: str = "map"
    odom_frame: str = "odom"
    base_frame: str = "base_footprint"
    # s of sim time between /map publications
    map_update_interval: float = field(default=2.0, metadata=constraint(non_negative, ">= 0 (s)"))
    # s (wall) between map -> odom publications; <= 0: only after each filter update
    transform_publish_period: float = 0.05
    # s: map -> odom is dated this far ahead, as GMapping does (its default: the publish period)
    tf_delay: float = 0.05
    # s (wall) to wait for odom -> base_footprint at a scan's time
    tf_timeout: float = field(default=0.5, metadata=constraint(non_negative, ">= 0 (s)"))
    # what -1 cells become in map_binary (the DWA's 0/1 grid)
    unknown_cells: str = field(
        default="free", metadata=constraint(lambda u: u in UNKNOWN_POLICIES, f"one of {UNKNOWN_POLICIES}")
    )
    seed: int = 0
    # localization: where the robot stood when odometry read zero, [x, y, yaw] in the map frame
    initial_pose: tuple[float, float, float] = field(
        default_factory=_list_default(0.0, 0.0, 0.0),
        metadata=constraint(_finite_pose, "[x, y, yaw] in the map frame (finite numbers)"),
    )
    # s (wall) between saves of the localization estimate to ~saved_pose; <= 0: never
    save_pose_period: float = 2.0
    # map -> odom written by a previous run of the node (a respawn resumes from it); []: none
    saved_pose: tuple[float, ...] = field(
        default_factory=_list_default(),
        metadata=constraint(lambda p: p == [] or _finite_pose(p), "[] or map -> odom [x, y, yaw] (finite numbers)"),
    )

    def __post_init__(self) -> None:
        # The parameter server and YAML give lists (hence the list defaults, which fix the accepted type); tuples
        # keep the frozen config unchanged.
        object.__setattr__(self, "initial_pose", tuple(float(v) for v in self.initial_pose))
        object.__setattr__(self, "saved_pose", tuple(float(v) for v in self.saved_pose))


def slam_node_config(params: dict[str, Any] | None, source: str = "slam_node", prefix: str = "") -> SlamNodeConfig:
    """slam_node's config from its private parameters; ~slam may use slam_gmapping's names."""
    if isinstance(params, dict) and "slam" in params:
        params = {**params, "slam": _our_names(params["slam"], source, prefix + "slam.")}
    return from_dict(SlamNodeConfig, params, source=source, prefix=prefix)
