"""Typed simulator configuration (defaults are the TurtleBot3 Burger with an LDS-01), loaded from plain dicts/YAML."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, TypeVar

from tb_stage_sim.errors import ConfigError

T = TypeVar("T")


def positive(x: float) -> bool:
    return x > 0


def non_negative(x: float) -> bool:
    return x >= 0


def unit_interval(x: float) -> bool:
    return 0.0 <= x <= 1.0


def constraint(check: Any, what: str) -> dict:
    return {"check": check, "what": what}


@dataclass(frozen=True)
class LidarConfig:
    beams: int = field(default=360, metadata=constraint(positive, "a positive integer"))
    angle_min: float = 0.0
    range_min: float = field(default=0.12, metadata=constraint(non_negative, ">= 0"))
    range_max: float = field(default=3.5, metadata=constraint(positive, "> 0"))
    # Mount of base_scan in base_footprint (x, y, z) and base_link's height: the Burger's URDF.
    mount_x: float = -0.032
    mount_y: float = 0.0
    mount_z: float = 0.182
    base_link_z: float = 0.010
    # Gaussian range noise: sigma = noise_std + noise_rel * range (LDS-01 datasheet: ~0.015 m near, 5 % far).
    noise_std: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))
    noise_rel: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))
    # Value for beams without a valid return: "inf" (REP 117) or "zero" (what hls_lfcd_lds_driver publishes).
    no_return: str = field(default="inf", metadata=constraint(lambda s: s in ("inf", "zero"), "'inf' or 'zero'"))
    scan_time: float = field(default=0.2, metadata=constraint(positive, "> 0"))

    @property
    def angle_increment(self) -> float:
        return 2.0 * math.pi / self.beams


@dataclass(frozen=True)
class OdometryNoiseConfig:
    """Wheel slip: each period's driven distance and rotation are scaled by (1 + N(0, sigma))."""

    linear: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))
    angular: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))


@dataclass(frozen=True)
class SimConfig:
    control_period: float = field(default=0.2, metadata=constraint(positive, "> 0 (seconds)"))
    substeps: int = field(default=10, metadata=constraint(positive, "a positive integer"))
    max_linear: float = field(default=0.22, metadata=constraint(positive, "> 0 (m/s)"))
    max_angular: float = field(default=2.84, metadata=constraint(positive, "> 0 (rad/s)"))
    robot_radius: float = field(default=0.105, metadata=constraint(positive, "> 0 (m)"))
    lidar: LidarConfig = field(default_factory=LidarConfig)
    odom_noise: OdometryNoiseConfig = field(default_factory=OdometryNoiseConfig)


def from_dict(cls: type[T], data: dict | None, source: str = "config", prefix: str = "") -> T:
    """Build a config dataclass from a (possibly partial) mapping; unknown keys and bad values name their field."""
    data = {} if data is None else data
    if not isinstance(data, dict):
        raise ConfigError(f"{source}: field '{prefix or cls.__name__}': expected a mapping, got {data!r}")
    names = {f.name: f for f in dataclasses.fields(cls)}
    unknown = set(data) - set(names)
    if unknown:
        raise ConfigError(f"{source}: unknown field(s) {sorted(prefix + k for k in unknown)}; allowed: {sorted(names)}")
    kwargs: dict[str, Any] = {}
    for name, value in data.items():
        f = names[name]
        fname = prefix + name
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
        if dataclasses.is_dataclass(default):
            kwargs[name] = from_dict(type(default), value, source, fname + ".")
            continue
        kwargs[name] = _coerce(value, type(default), fname, source)
        check = f.metadata.get("check")
        if check is not None and not check(kwargs[name]):
            raise ConfigError(f"{source}: field '{fname}': expected {f.metadata['what']}, got {value!r}")
    return cls(**kwargs)


def _coerce(value: Any, kind: type, fname: str, source: str) -> Any:
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise ConfigError(f"{source}: field '{fname}': expected a finite number, got {value!r}")
        return float(value)
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ConfigError(f"{source}: field '{fname}': expected an integer, got {value!r}")
        return value
    if not isinstance(value, kind):
        raise ConfigError(f"{source}: field '{fname}': expected {kind.__name__}, got {value!r}")
    return value
