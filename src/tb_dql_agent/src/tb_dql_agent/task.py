"""The navigation task of paper §3.1-3.2 on top of any robot: state, ROBOTIS stage-1 reward, goals, termination."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tb_dql_agent.config import TaskConfig
from tb_dql_agent.observation import build_state, sanitize_ranges

GoalSampler = Callable[
    [np.random.Generator, "tuple[float, float] | None", "tuple[float, float]"], "tuple[float, float]"
]


def yaw_reward(heading: float, action: int) -> float:
    """ROBOTIS stage 1: a triangle wave, +1 when the action's turn matches the heading, -1 when opposite."""
    angle = -math.pi / 4 + heading + (math.pi / 8) * action + math.pi / 2
    return 1.0 - 4.0 * abs(0.5 - math.modf(0.25 + ((0.5 * angle) % (2 * math.pi)) / math.pi)[0])


@dataclass(frozen=True)
class Outcome:
    reward: float
    goal_reached: bool
    collision: bool
    timeout: bool

    @property
    def done(self) -> bool:
        return self.collision or self.timeout


class NavigationTask:
    """One goal at a time; a reached goal is replaced at once and the episode goes on (§3.2)."""

    def __init__(self, config: TaskConfig, beam_angles: np.ndarray, goal_sampler: GoalSampler, scaled: bool = True):
        self.config, self.scaled = config, scaled
        self.beam_angles = np.asarray(beam_angles, dtype=np.float64)
        self.sample_goal = goal_sampler
        self.goal: tuple[float, float] | None = None
        self.goal_distance = 1.0
        self.steps = 0
        self.state = np.zeros(config.beams + 4, dtype=np.float32)

    @property
    def obs_dim(self) -> int:
        return self.config.beams + 4

    def current_goal(self) -> tuple[float, float]:
        """The goal being driven to; there is none before start_episode."""
        if self.goal is None:
            raise RuntimeError("NavigationTask: no goal yet (start_episode assigns the first)")
        return self.goal

    def _assign_goal(self, pose: tuple[float, float, float], rng: np.random.Generator) -> None:
        self.goal = self.sample_goal(rng, self.goal, (pose[0], pose[1]))
        self.goal_distance = max(math.hypot(self.goal[0] - pose[0], self.goal[1] - pose[1]), 1e-6)

    def start_episode(
        self, ranges: np.ndarray, pose: tuple[float, float, float], rng: np.random.Generator
    ) -> np.ndarray:
        self.steps = 0
        self._assign_goal(pose, rng)
        return self.observe(ranges, pose)

    def observe(self, ranges: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
        clean = sanitize_ranges(ranges, self.config.range_max, self.config.beams)
        self._clean = clean
        return build_state(
            clean, self.beam_angles, pose, self.current_goal(), self.config.range_max, self.state, self.scaled
        )

    def step(
        self,
        action: int | None,
        ranges: np.ndarray,
        pose: tuple[float, float, float],
        collided: bool,
        rng: np.random.Generator,
    ) -> tuple[np.ndarray, Outcome]:
        """Score the step that just ran for `action`, the action credited with it (None: none of the actions ran,
        so the step earns no heading reward, only a collision's or a goal's); assigns the next goal when this one
        was reached."""
        cfg = self.config
        self.steps += 1
        state = self.observe(ranges, pose)
        goal = self.current_goal()
        distance = math.hypot(goal[0] - pose[0], goal[1] - pose[1])
        heading = float(state[cfg.beams]) * math.pi if self.scaled else float(state[cfg.beams])
        collision = collided or float(self._clean.min()) < cfg.collision_distance
        goal_reached = not collision and distance < cfg.goal_tolerance
        if collision:
            reward = cfg.reward_collision
        elif goal_reached:
            reward = cfg.reward_goal
        elif action is None:
            reward = 0.0
        else:
            reward = round(yaw_reward(heading, action) * 5, 2) * 2.0 ** (distance / self.goal_distance)
        if goal_reached:
            self._assign_goal(pose, rng)
            state = self.observe(ranges, pose)
        timeout = not collision and self.steps >= cfg.max_steps
        return state, Outcome(reward, goal_reached, collision, timeout)
