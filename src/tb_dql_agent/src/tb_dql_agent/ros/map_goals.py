"""Goals on the latest map from a topic (a saved map, or the growing SLAM map): each new map replaces the sampler,
built in the subscriber's thread so the control loop never waits for it. The maps are handed in (`on_map`)."""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np
import rospy
from nav_msgs.msg import OccupancyGrid

from tb_dql_agent.goals import MapGoalSampler, Point

SamplerFactory = Callable[[np.ndarray, float, tuple[float, float]], MapGoalSampler]


class MapGoals:
    def __init__(self, topic: str, make_sampler: SamplerFactory):
        self.topic, self.make_sampler = topic, make_sampler  # topic: its resolved name, for messages
        self.sampler: MapGoalSampler | None = None
        self.ready = threading.Event()

    def on_map(self, msg: OccupancyGrid) -> None:
        # tb_slam's grid module loads numba: only a node that draws goals on a map pays for it
        from tb_slam.ros.msg_conversion import from_occupancy_grid

        try:
            grid, spec = from_occupancy_grid(msg, self.topic)
            sampler = self.make_sampler(grid, spec.resolution, (spec.origin_x, spec.origin_y))
        except ValueError as exc:
            level = rospy.logwarn if self.sampler is not None else rospy.logerr
            level(f"{self.topic}: no goals from this map ({exc}); keeping the previous one")
            return
        first = self.sampler is None
        self.sampler = sampler
        self.ready.set()
        if first:
            rospy.loginfo(f"goals from {self.topic}: {sampler.describe()}")

    def wait_ready(self, timeout: float) -> None:
        if not self.ready.wait(timeout):
            raise RuntimeError(f"~goal_source is 'map' but no usable map on {self.topic} within {timeout:.0f} s")

    def __call__(self, rng: np.random.Generator, previous: Point | None, robot: Point) -> Point:
        return self.sampler(rng, previous, robot)
