"""Typed simulator configuration (defaults are the TurtleBot3 Burger with an LDS-01), loaded from plain dicts/YAML."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from tb_common import burger
from tb_common.config import ConfigError, constraint, load, non_negative, positive
from tb_common.paths import share
from tb_stage_sim.battery import is_profile


@dataclass(frozen=True)
class LidarConfig:
    beams: int = field(default=360, metadata=constraint(positive, "a positive integer"))
    # > 0: each scan has beams - spread .. beams + spread beams, 2 pi / n apart (the LDS-02's count changes from scan
    # to scan), the count drawn from the simulator's RNG; 0: always `beams` (the LDS-01)
    beams_spread: int = field(default=0, metadata=constraint(lambda n: n >= 0, ">= 0"))
    angle_min: float = 0.0
    range_min: float = field(default=0.12, metadata=constraint(non_negative, ">= 0"))
    range_max: float = field(default=3.5, metadata=constraint(positive, "> 0"))
    # Mount of base_scan in base_footprint (x, y, z) and base_link's height: the Burger's URDF.
    mount_x: float = burger.SCAN_X
    mount_y: float = burger.SCAN_Y
    mount_z: float = burger.BASE_LINK_Z + burger.SCAN_Z
    base_link_z: float = burger.BASE_LINK_Z
    # Gaussian range noise. noise_split 0: sigma = noise_std + noise_rel * range; noise_split > 0 (a datasheet's two
    # bands): sigma = noise_std below noise_split metres, noise_rel * range from it on. Profiles: config/noise_*.yaml.
    noise_std: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))
    noise_rel: float = field(default=0.0, metadata=constraint(non_negative, ">= 0"))
    noise_split: float = field(default=0.0, metadata=constraint(non_negative, ">= 0 (m)"))
    # Value for beams without a valid return: "inf" (REP 117) or "zero" (what hls_lfcd_lds_driver publishes).
    no_return: str = field(default="inf", metadata=constraint(lambda s: s in ("inf", "zero"), "'inf' or 'zero'"))
    scan_time: float = field(default=0.2, metadata=constraint(positive, "> 0"))

    def __post_init__(self) -> None:
        if self.beams_spread >= self.beams:
            raise ConfigError(f"lidar.beams_spread: expected < lidar.beams ({self.beams}), got {self.beams_spread}")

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
    max_linear: float = field(default=burger.MAX_LINEAR, metadata=constraint(positive, "> 0 (m/s)"))
    max_angular: float = field(default=burger.MAX_ANGULAR, metadata=constraint(positive, "> 0 (rad/s)"))
    robot_radius: float = field(default=burger.RADIUS, metadata=constraint(positive, "> 0 (m)"))
    # Each wheel's speed limit, applied as the OpenCR firmware does (burger.MAX_WHEEL); 0: none, as Gazebo's diff
    # drive, where the paper trained.
    max_wheel_speed: float = field(default=0.0, metadata=constraint(non_negative, ">= 0 (m/s)"))
    wheel_separation: float = field(default=burger.WHEEL_SEPARATION, metadata=constraint(positive, "> 0 (m)"))
    lidar: LidarConfig = field(default_factory=LidarConfig)
    odom_noise: OdometryNoiseConfig = field(default_factory=OdometryNoiseConfig)


def config_dir() -> Path:
    """The simulator configs this package ships: sim.yaml and the noise profiles noise_<name>.yaml."""
    return share("tb_stage_sim", "config")


def default_sim_config_path() -> Path:
    return config_dir() / "sim.yaml"


def noise_profiles() -> list[str]:
    return sorted(p.stem.removeprefix("noise_") for p in config_dir().glob("noise_*.yaml"))


def noise_profile(name: str) -> SimConfig:
    """The simulator with a shipped noise profile (`noise:=NAME` on sim.launch)."""
    if name not in noise_profiles():
        raise ConfigError(f"noise profile {name!r}: expected one of {noise_profiles()}")
    return load(SimConfig, config_dir() / f"noise_{name}.yaml")


def load_sim_config(path: str | Path) -> SimConfig:
    return load(SimConfig, path)


MODES = ("lockstep", "realtime")


@dataclass(frozen=True)
class SimNodeConfig:
    """stage_sim_node's private parameters (~name); the physics and sensor model are ~sim (config/sim.yaml and a
    noise profile over it)."""

    mode: str = field(default="lockstep", metadata=constraint(lambda m: m in MODES, f"one of {MODES}"))
    sim: SimConfig = field(default_factory=SimConfig)
    world: str = "maze_physical"  # a shipped world's name or a world YAML's path
    seed: int = 0
    # realtime mode: sim seconds per wall second, and /clock ticks per sim second
    real_time_factor: float = field(default=1.0, metadata=constraint(positive, "> 0"))
    clock_rate: float = field(default=100.0, metadata=constraint(positive, "> 0 (Hz)"))
    # realtime mode: stop when no /cmd_vel came for this long (sim s), like the OpenCR firmware's motor timeout
    cmd_vel_timeout: float = field(default=0.5, metadata=constraint(non_negative, ">= 0 (s)"))
    # false: exactly a robot's bringup interface (no reset/teleport/set_goal, no contact topic)
    services: bool = True
    # base_footprint -> base_link -> base_scan on /tf_static; false: as ROBOTIS's turtlebot3_robot.launch, which
    # leaves them to robot_state_publisher (turtlebot3_remote.launch)
    static_tf: bool = True
    # s added to every sensor stamp (scan, odometry, tf), not to /clock: a robot whose clock runs ahead of the PC's
    stamp_offset: float = field(default=0.0, metadata=constraint(non_negative, ">= 0 (s)"))
    # battery_state (sensor_msgs/BatteryState) as turtlebot3_core publishes it, scripted: [[sim s, volts], ...]
    # (linear between the points, the last held); empty: none
    battery: tuple = field(default=(), metadata=constraint(is_profile, "[[t, volts], ...], t increasing, volts > 0"))
    world_frame: str = "world"
    odom_frame: str = "odom"
    base_frame: str = "base_footprint"
    base_link_frame: str = "base_link"
    scan_frame: str = "base_scan"
