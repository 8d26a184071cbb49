"""Shared by the agent rostests: wait for the agent node to finish its episodes, compare its metrics.csv rows."""

from __future__ import annotations

import math
import threading
import unittest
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


def assert_same_rows(test: unittest.TestCase, rows: list[dict[str, str]], metrics: list) -> None:
    """The graph's metrics.csv rows equal the in-process EpisodeMetrics, field by field, floats exactly."""
    for ros, local in zip(rows, metrics, strict=True):
        for key, value in vars(local).items():
            got, where = ros[key], f"episode {local.episode}: {key}"
            if isinstance(value, float) and math.isnan(value):
                test.assertEqual(got, "nan", where)
            elif isinstance(value, float):
                test.assertEqual(float(got), value, where)
            else:
                test.assertEqual(got, str(value), where)
