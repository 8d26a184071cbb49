"""Which of the DQN's actions a takeover blocked from a collision (learner.blocked_actions).

While the DWA drives, the DQN still proposes an action every step; the arbiter overrides it. Those proposals are
where the DQN is near a wall, the states it never drives from itself behind the arbiter. An action is blocked from a
collision when driving it for one control period, with the scan's returns as fixed points, brings the LiDAR within
the task's collision distance of one of them: the step that would have ended the episode. Such a proposal is stored
as what it would have been, a collision (the collision reward, terminal), as Saunders et al.'s blocker gives a
blocked catastrophic action a negative reward to learn from ("Trial without Error", AAMAS 2018). Only a one-step
outcome is labelled: what the action would have led to later is left to bootstrapping.

On a step the DQN drove, the same look with the arbiter's takeover distance (learner.blocked_distance) finds the
actions after which the DWA would have taken over: with learner.takeover_terminal a takeover is a collision to the
learner, so each of them is stored as the one the DQN took would be."""

from __future__ import annotations

import math

import numpy as np

from tb_common import burger
from tb_dql_agent.actions import ANGULAR, LINEAR, N_ACTIONS


class OneStepShield:
    def __init__(
        self,
        beam_angles: np.ndarray,
        collision_distance: float,
        range_max: float,
        period: float = 0.2,
        samples: int = 4,
        mount: tuple[float, float] = (burger.SCAN_X, burger.SCAN_Y),
    ):
        """beam_angles: the scan's beam directions in the LiDAR frame (rad); samples: points along the period at
        which the LiDAR's distance is checked (the last at its end)."""
        if not (collision_distance > 0 and range_max > 0 and period > 0 and samples >= 1):
            raise ValueError(
                f"shield: expected positive collision distance, range and period, and samples >= 1, got "
                f"{collision_distance}, {range_max}, {period}, {samples}"
            )
        self.cos, self.sin = np.cos(beam_angles), np.sin(beam_angles)
        self.collision_distance, self.range_max = collision_distance, range_max
        mx, my = mount
        # where the LiDAR is after t of each action's arc, in the base frame at the step's start: (actions, samples, 2)
        times = period * np.arange(1, samples + 1) / samples
        positions = np.empty((N_ACTIONS, samples, 2))
        for k, w in enumerate(ANGULAR):
            for j, t in enumerate(times):
                a = w * t
                dx, dy = (LINEAR * t, 0.0) if w == 0 else (LINEAR / w * math.sin(a), LINEAR / w * (1 - math.cos(a)))
                positions[k, j] = dx + math.cos(a) * mx - math.sin(a) * my, dy + math.sin(a) * mx + math.cos(a) * my
        self.positions, self.mount = positions, np.array([mx, my])

    def collides(self, ranges: np.ndarray, distance: float | None = None) -> np.ndarray:
        """(N_ACTIONS,) bool: which actions bring the LiDAR within `distance` (default the collision distance) of a
        return this step. Returns that are missing (inf, NaN, 0) or beyond range_max see nothing."""
        r = np.asarray(ranges, dtype=float)
        seen = np.isfinite(r) & (r > 0) & (r <= self.range_max)
        if not seen.any():
            return np.zeros(N_ACTIONS, dtype=bool)
        points = self.mount + np.stack([r[seen] * self.cos[seen], r[seen] * self.sin[seen]], axis=1)  # base frame
        gaps = np.linalg.norm(points[None, None, :, :] - self.positions[:, :, None, :], axis=-1)
        return gaps.min(axis=(1, 2)) < (self.collision_distance if distance is None else distance)

    def blocked(self, mode: str, proposed: int, ranges: np.ndarray, distance: float | None = None) -> list[int]:
        """The actions to store as collisions: the DQN's proposal if it collides within `distance` (`proposed`),
        every action that does (`all`), none (`none`, the paper)."""
        if mode == "none":
            return []
        hits = self.collides(ranges, distance)
        if mode == "proposed":
            return [proposed] if hits[proposed] else []
        return [k for k in range(N_ACTIONS) if hits[k]]
