"""The simulator: one robot in one world, stepped one control period at a time, on integer-nanosecond sim time."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from tb_common import se2
from tb_stage_sim.collision import advance, disc_clearance
from tb_stage_sim.config import SimConfig
from tb_stage_sim.errors import WorldError
from tb_stage_sim.kinematics import check_command, integrate_arc, wrap_angle
from tb_stage_sim.lidar import Lidar
from tb_stage_sim.world import World


class Pose2D(NamedTuple):
    """(x, y, yaw), so tb_common.se2 takes it as it is."""

    x: float
    y: float
    yaw: float


@dataclass(frozen=True)
class StepResult:
    time_ns: int
    collided: bool
    contact: tuple[float, float] | None
    command_problem: str  # empty when the command was used as given
    driven: tuple[float, float] | None = None  # what the wheels drove instead, when one was at its limit


class Simulator:
    """Ground truth lives in the world frame; odometry in an `odom` frame anchored at the spawn pose."""

    def __init__(self, world: World, config: SimConfig | None = None, seed: int = 0, start_time_ns: int = 0):
        self.world = world
        self.config = config or SimConfig()
        self.lidar = Lidar(self.config.lidar)
        self.rng = np.random.default_rng(seed)
        self.period_ns = round(self.config.control_period * 1e9)
        self.time_ns = start_time_ns
        self.spawn = Pose2D(*world.spawn)
        self.goal: tuple[float, float] | None = None
        self.reset()

    # --- state -------------------------------------------------------------------------------------------------
    @property
    def time(self) -> float:
        return self.time_ns * 1e-9

    @property
    def pose(self) -> Pose2D:
        return Pose2D(self._x, self._y, self._th)

    @property
    def odom_pose(self) -> Pose2D:
        return Pose2D(self._ox, self._oy, self._oth)

    @property
    def velocity(self) -> tuple[float, float]:
        """The executed (v, w) over the last period, as the wheel encoders would report it."""
        return self._v, self._w

    def state_dict(self) -> dict:
        """Everything that moves (pose, odometry, velocity, the clock, the random stream), to continue from a
        checkpoint where the robot stands rather than at its spawn pose."""
        # plain floats: the kernels hand back numpy scalars, which a weights_only checkpoint load refuses
        return {
            "pose": [float(v) for v in (self._x, self._y, self._th)],
            "odom": [float(v) for v in (self._ox, self._oy, self._oth)],
            "velocity": [float(self._v), float(self._w)],
            "time_ns": int(self.time_ns),
            "rng": self.rng.bit_generator.state,
        }

    def load_state_dict(self, state: dict) -> None:
        for key, size in (("pose", 3), ("odom", 3), ("velocity", 2)):
            values = state.get(key)
            if values is None or len(values) != size or not all(math.isfinite(float(v)) for v in values):
                raise WorldError(f"simulator state: '{key}' expected {size} finite numbers, got {values!r}")
        self._x, self._y, self._th = (float(v) for v in state["pose"])
        self._ox, self._oy, self._oth = (float(v) for v in state["odom"])
        self._v, self._w = (float(v) for v in state["velocity"])
        self.time_ns = int(state["time_ns"])
        self.rng.bit_generator.state = state["rng"]

    def reset(self) -> None:
        """Robot back to its spawn pose, stopped, odometry zeroed; sim time keeps running (never rewinds)."""
        self.teleport(self.spawn)
        self._ox = self._oy = self._oth = 0.0  # exactly: inverse(spawn) * spawn can leave 1e-17 residues

    def teleport(self, pose: Pose2D) -> None:
        """Move the robot; odometry jumps with it, as if the robot had driven there without slip."""
        values = (pose.x, pose.y, pose.yaw)
        if not all(math.isfinite(v) for v in values):
            raise WorldError(f"teleport: pose must be finite, got {values}")
        if not self.world.is_free(pose.x, pose.y, self.config.robot_radius):
            raise WorldError(
                f"teleport: ({pose.x:.3f}, {pose.y:.3f}) is not free for the {self.config.robot_radius} m robot disc "
                f"in world '{self.world.name}'"
            )
        self._x, self._y, self._th = pose.x, pose.y, wrap_angle(pose.yaw)
        rel = Pose2D(*se2.relative(self.spawn, self.pose))
        self._ox, self._oy, self._oth = rel.x, rel.y, rel.yaw
        self._v = self._w = 0.0

    # --- stepping ----------------------------------------------------------------------------------------------
    def step(self, v: float, w: float) -> StepResult:
        """Drive (v, w) for one control period with collision checks at every substep."""
        cfg = self.config
        cmd = check_command(v, w, cfg.max_linear, cfg.max_angular, cfg.max_wheel_speed, cfg.wheel_separation)
        dt = cfg.control_period
        x, y, th, driven, collided, cx, cy = advance(
            self._x,
            self._y,
            self._th,
            cmd.linear,
            cmd.angular,
            dt,
            cfg.substeps,
            cfg.robot_radius,
            self.world.segments,
            self.world.circles,
        )
        self._x, self._y, self._th = x, y, th
        self._update_odometry(cmd.linear, cmd.angular, driven)
        self.time_ns += self.period_ns
        driven_cmd = (cmd.linear, cmd.angular) if cmd.wheel_limited else None
        return StepResult(self.time_ns, collided, (cx, cy) if collided else None, cmd.problem, driven_cmd)

    def _update_odometry(self, v: float, w: float, driven: float) -> None:
        noise = self.config.odom_noise
        if noise.linear > 0 or noise.angular > 0:
            slip_v, slip_w = self.rng.standard_normal(2)
            v *= 1.0 + noise.linear * slip_v
            w *= 1.0 + noise.angular * slip_w
        dt = self.config.control_period
        self._ox, self._oy, self._oth = integrate_arc(self._ox, self._oy, self._oth, v, w, driven)
        self._v, self._w = v * driven / dt, w * driven / dt

    def scan(self) -> np.ndarray:
        return self.lidar.measure(self._x, self._y, self._th, self.world, self.rng)

    def clearance(self) -> float:
        """Gap between the robot disc and the closest geometry (m)."""
        return disc_clearance(self._x, self._y, self.config.robot_radius, self.world.segments, self.world.circles)[0]
