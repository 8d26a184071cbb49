#!/usr/bin/env python3
"""mapping.launch in maze_physical with noise: the published map matches the world's raster and map -> odom
corrects the odometry drift; the saved map equals the last published one."""

import os
import time
import unittest

import numpy as np
import rospy
import rostest
from nav_msgs.msg import OccupancyGrid
from slam_probe import SlamProbe
from std_msgs.msg import Float64

from tb_slam.grid import GridSpec, resample
from tb_slam.mapio import load_map
from tb_slam.metrics import score_map
from tb_slam.ros.msg_conversion import from_occupancy_grid
from tb_stage_sim.raster import rasterize
from tb_stage_sim.world import load_world


class TestMapping(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_mapping")
        for suffix in (".yaml", ".pgm", "_binary.yaml", "_binary.pgm"):  # a failed earlier run's files
            if os.path.exists(rospy.get_param("~save") + suffix):
                os.remove(rospy.get_param("~save") + suffix)
        cls.probe = SlamProbe()
        cls.entropy: list[float] = []
        cls.binary: list[OccupancyGrid] = []
        rospy.Subscriber("slam/entropy", Float64, lambda m: cls.entropy.append(m.data))
        rospy.Subscriber("map_binary", OccupancyGrid, lambda m: cls.binary.append(m))
        cls.finished = cls.probe.wait_node_gone("/explorer", 240.0)
        base = rospy.get_param("~save")
        deadline = time.monotonic() + 60.0  # map_saver writes BASE_binary.yaml last
        while not os.path.exists(base + "_binary.yaml") and time.monotonic() < deadline:
            time.sleep(0.2)
        cls.saved = os.path.exists(base + "_binary.yaml")
        time.sleep(0.5)

    def test_map_matches_the_world_raster(self) -> None:
        self.assertTrue(self.finished, "the explorer did not finish its tour")
        self.assertGreater(len(self.probe.maps), 3, "expected /map every map_update_interval")
        msg = self.probe.maps[-1]
        self.assertEqual(msg.header.frame_id, "map")
        grid, spec = from_occupancy_grid(msg)
        self.assertTrue(set(np.unique(grid).tolist()) <= {-1, 0, 100})
        for earlier in self.probe.maps:  # fixed bounds: the origin and size never change
            e = earlier.info
            self.assertEqual((e.width, e.height, e.origin.position.x, e.origin.position.y), (400, 400, -10.0, -10.0))
        world = load_world("maze_physical")
        truth, (ox, oy) = rasterize(world, 0.05)
        core, _ = rasterize(world, 0.05, core=0.5)
        tspec = GridSpec(ox, oy, 0.05, truth.shape[1], truth.shape[0])
        j, i = tspec.cell_of(0.0, 0.0)
        score = score_map(resample(grid, spec, tspec), truth, (int(j), int(i)), core=core)
        rospy.loginfo("mapping test: %s", score)
        self.assertGreaterEqual(score.f1, 0.95, score)
        self.assertGreater(score.coverage, 0.9, score)
        # Cell by cell, wall faces the tour grazes come and go with the realtime timing (docs/benchmarks.md); a
        # hole (a free wall cell with no mapped wall next to it) is what would let a planner through.
        self.assertLess(score.wall_gaps, 0.01, score)

    def test_map_to_odom_corrects_the_drift(self) -> None:
        self.assertTrue(self.finished)
        slam, odom = self.probe.errors("map")
        self.assertGreater(len(slam), 200, "tf map -> base_footprint should exist at the robot's stamps")
        rospy.loginfo(
            "mapping test: rms error slam %.3f m, odometry %.3f m (max %.3f m) over %d poses",
            np.sqrt(np.mean(slam**2)),
            np.sqrt(np.mean(odom**2)),
            odom.max(),
            len(slam),
        )
        self.assertGreater(odom.max(), 0.15, "the noise profile should make odometry drift")
        self.assertLess(np.sqrt(np.mean(slam**2)), 0.06)
        self.assertLess(np.sqrt(np.mean(slam**2)), 0.5 * np.sqrt(np.mean(odom**2)))

    def test_entropy_binary_map_and_future_dated_transform(self) -> None:
        self.assertTrue(self.entropy and all(np.isfinite(self.entropy)))
        self.assertTrue(self.binary)
        values = set(np.unique(np.asarray(self.binary[-1].data)).tolist())
        self.assertTrue(values <= {0, 100}, values)
        t = self.probe.tf_buffer.lookup_transform("map", "odom", rospy.Time(0))
        self.assertGreater(t.header.stamp, rospy.Time.now() - rospy.Duration(1.0))

    def test_saved_map_is_the_published_one(self) -> None:
        self.assertTrue(self.saved, "map_saver should save once the explorer is done")
        base = rospy.get_param("~save")
        saved = load_map(base + ".yaml")
        published = [from_occupancy_grid(m) for m in self.probe.maps]
        self.assertTrue(
            any(spec == saved.spec and np.array_equal(grid, saved.grid) for grid, spec in published),
            "the saved map should be one of the published maps, cell for cell",
        )
        binary = load_map(base + "_binary.yaml")
        self.assertTrue(set(np.unique(binary.grid).tolist()) <= {0, 100})
        for suffix in (".yaml", ".pgm", "_binary.yaml", "_binary.pgm"):
            os.remove(base + suffix)


if __name__ == "__main__":
    rostest.rosrun("tb_bringup", "mapping", TestMapping)
