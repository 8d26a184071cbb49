"""What the training loop drives: the Env protocol and one step's result. The simulator (tb_bringup.sim_env) and
the ROS graph (tb_dql_agent.ros.env) implement it; nothing here knows either."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import numpy as np

Pose = tuple[float, float, float]


@dataclass(frozen=True)
class StepResult:
    ranges: np.ndarray
    pose: Pose
    collided: bool  # the simulator reported contact (always False on a robot)
    assisted: bool = False  # another controller (the DWA arbiter) drove this step
    executed: tuple[float, float] | None = None  # (v, w) actually sent when assisted; None: the robot was stopped
    # A person held the robot (e-stop, teleop) instead: the action did not run, and what the robot did meanwhile is
    # not its consequence. The loop learns nothing from the step and does not count it; the observation is current.
    held: bool = False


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
