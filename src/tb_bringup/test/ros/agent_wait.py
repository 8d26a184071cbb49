"""Shared by the agent rostests: wait for the agent node to finish its episodes."""

from __future__ import annotations

import threading
from pathlib import Path

import rospy

from tb_msgs.msg import EpisodeMetrics


def wait_for_episodes(out: Path, episodes: int, timeout: float = 200.0) -> list[EpisodeMetrics]:
    """The /dql/episode_metrics messages once `episodes` were reported and OUT/metrics.csv exists, else [] (wall
    time: sim time does not pass while nodes wait in lockstep)."""
    last: list[EpisodeMetrics] = []
    sub = rospy.Subscriber("/dql/episode_metrics", EpisodeMetrics, last.append)
    csv_path = out / "metrics.csv"
    try:
        for _ in range(int(timeout * 10)):
            if last and last[-1].episode == episodes and csv_path.exists():
                return last
            threading.Event().wait(0.1)
        return []
    finally:
        sub.unregister()
