"""A scripted waypoint follower: drives a robot through a world without learning (demos, SLAM exploration runs)."""

from __future__ import annotations

import math
from collections.abc import Sequence

from tb_stage_sim.kinematics import wrap_angle


class WaypointFollower:
    """Turn toward the next waypoint, drive when roughly facing it; `done` once the last one is within tolerance."""

    def __init__(
        self,
        waypoints: Sequence[tuple[float, float]],
        linear: float = 0.2,
        max_angular: float = 1.5,
        tolerance: float = 0.08,
        turn_gain: float = 2.5,
    ):
        if not waypoints:
            raise ValueError("WaypointFollower: expected at least one waypoint, got none")
        self.waypoints = list(waypoints)
        self.index = 0
        self.linear, self.max_angular, self.tolerance, self.turn_gain = linear, max_angular, tolerance, turn_gain

    @property
    def done(self) -> bool:
        return self.index >= len(self.waypoints)

    def command(self, x: float, y: float, yaw: float) -> tuple[float, float]:
        while not self.done:
            gx, gy = self.waypoints[self.index]
            if math.hypot(gx - x, gy - y) > self.tolerance:
                break
            self.index += 1
        if self.done:
            return 0.0, 0.0
        error = wrap_angle(math.atan2(gy - y, gx - x) - yaw)
        w = max(-self.max_angular, min(self.max_angular, self.turn_gain * error))
        # Slow down while badly misaligned so the arc does not swing into walls.
        v = self.linear * max(0.0, math.cos(error)) ** 4
        return v, w


MAZE_TOUR = [(0.2, 1.75), (1.25, 1.75), (1.4, 0.1), (2.5, 0.1), (2.5, 1.9), (3.0, 1.9)]
# Through the maze and back to the start: the second pass sees the walls again, as a SLAM exploration run should.
MAZE_LOOP = [*MAZE_TOUR, (2.5, 1.9), (2.5, 0.1), (1.4, 0.1), (1.25, 1.75), (0.2, 1.75), (0.0, 0.0)]
TOURS = {"maze_tour": MAZE_TOUR, "maze_loop": MAZE_LOOP}
