"""Typed SLAM configuration. Defaults are TurtleBot3's gmapping_params.yaml except where docs/method.md says why not."""

from __future__ import annotations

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


def slam_config(data: dict[str, Any] | None, source: str = "slam config") -> SlamConfig:
    """Build a SlamConfig from our names or slam_gmapping's (e.g. TurtleBot3's gmapping_params.yaml)."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: expected a mapping, got {data!r}")
    renamed: dict[str, Any] = {}
    for key, value in data.items():
        if key in GMAPPING_IGNORED:
            continue
        name = GMAPPING_NAMES.get(key, key)
        if name in renamed:
            raise ConfigError(f"{source}: field '{name}' given twice (as '{key}' and under another name)")
        renamed[name] = value
    return from_dict(SlamConfig, renamed, source=source)
