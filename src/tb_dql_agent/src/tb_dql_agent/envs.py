"""Robots the training loop can drive. `SimEnv` steps the tb_stage_sim core in-process, exactly as the simulator
node does in lockstep, so in-process and ROS training see the same numbers."""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import Protocol

import numpy as np

from tb_dql_agent.actions import command
from tb_stage_sim.config import SimConfig
from tb_stage_sim.kinematics import quaternion_from_yaw, yaw_from_quaternion
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import World

Pose = tuple[float, float, float]


def yaw_through_quaternion(yaw: float) -> float:
    """The yaw a subscriber recovers from the quaternion the node publishes (keeps both paths bit-identical)."""
    x, y, z, w = quaternion_from_yaw(yaw)
    return yaw_from_quaternion(SimpleNamespace(x=x, y=y, z=z, w=w))


@dataclass(frozen=True)
class StepResult:
    ranges: np.ndarray
    pose: Pose
    collided: bool  # the simulator reported contact (always False on a robot)
    assisted: bool = False  # another controller (the DWA arbiter) drove this step
    executed: tuple[float, float] | None = None  # (v, w) actually sent when assisted; None: the robot was stopped


class EpisodeInterruptedError(Exception):
    """The episode cannot go on and cannot be scored: the world changed under it (a simulator restart, time going
    back) or the robot could not be driven for too long (a node missing). The loop plays the episode again."""


class Env(Protocol):
    beam_angles: np.ndarray

    # reset and step may raise EpisodeInterruptedError
    def reset(self) -> tuple[np.ndarray, Pose]: ...

    def step(self, action: int) -> StepResult: ...

    def set_goal(self, goal: tuple[float, float]) -> None: ...

    def state_dict(self) -> dict: ...

    def load_state_dict(self, state: dict) -> None: ...


class SimEnv:
    def __init__(self, world: World, config: SimConfig | None = None, seed: int = 0):
        self.sim = Simulator(
            world, config, seed=seed, start_time_ns=round((config or SimConfig()).control_period * 1e9)
        )
        self.beam_angles = self.sim.lidar.angles
        self.sim.scan()  # the node publishes a first observation at start-up

    def _pose(self) -> Pose:
        p = self.sim.odom_pose
        return (p.x, p.y, yaw_through_quaternion(p.yaw))

    def reset(self) -> tuple[np.ndarray, Pose]:
        self.sim.reset()
        self.sim.time_ns += self.sim.period_ns  # as the node does after a reset in lockstep
        return self.sim.scan(), self._pose()

    def step(self, action: int) -> StepResult:
        result = self.sim.step(*command(action))
        return StepResult(self.sim.scan(), self._pose(), result.collided)

    def set_goal(self, goal: tuple[float, float]) -> None:
        self.sim.goal = goal

    def state_dict(self) -> dict:
        return {"rng": self.sim.rng.bit_generator.state, "time_ns": self.sim.time_ns}

    def load_state_dict(self, state: dict) -> None:
        self.sim.rng.bit_generator.state = state["rng"]
        self.sim.time_ns = int(state["time_ns"])
