"""`SimEnv`: the training loop's Env on the tb_stage_sim core in-process, stepped exactly as the simulator node does
in lockstep, so in-process and ROS training see the same numbers."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from tb_common.se2 import quaternion_from_yaw, yaw_from_quaternion
from tb_dql_agent.actions import command
from tb_dql_agent.env import Pose, StepResult
from tb_stage_sim.config import SimConfig
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import World


def yaw_through_quaternion(yaw: float) -> float:
    """The yaw a subscriber recovers from the quaternion the node publishes (keeps both paths bit-identical)."""
    x, y, z, w = quaternion_from_yaw(yaw)
    return yaw_from_quaternion(SimpleNamespace(x=x, y=y, z=z, w=w))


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
