#!/usr/bin/env python3
"""map_server serves a saved map on the latched /map and static_map; map_saver writes back the same files; bad
map files make map_server exit with one line naming the file and field."""

import os
import subprocess
import tempfile
import threading
import unittest
from pathlib import Path

import numpy as np
import rospy
import rostest
import yaml
from nav_msgs.msg import OccupancyGrid
from nav_msgs.srv import GetMap

from tb_slam.grid import GridSpec
from tb_slam.mapio import load_map, save_map
from tb_slam.ros.msg_conversion import from_occupancy_grid

GRID = np.zeros((30, 40), dtype=np.int8)
GRID[0, :] = GRID[-1, :] = GRID[:, 0] = GRID[:, -1] = 100
GRID[10:15, 20:25] = -1
SPEC = GridSpec(-1.0, -0.5, 0.05, 40, 30)


class TestMapServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        rospy.init_node("test_map_server")
        cls.tmp = Path(tempfile.mkdtemp(prefix="tb_slam_map_server_"))
        save_map(cls.tmp / "room", GRID, SPEC)

    def _serve(self, path: Path, name: str) -> subprocess.Popen:
        return subprocess.Popen(
            ["rosrun", "tb_slam", "map_server", str(path), f"__name:={name}"],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
            env=dict(os.environ),
        )

    def test_serves_and_saves_the_map(self) -> None:
        server = self._serve(self.tmp / "room.yaml", "room_map_server")
        try:
            got: list[OccupancyGrid] = []
            ready = threading.Event()
            sub = rospy.Subscriber("map", OccupancyGrid, lambda m: (got.append(m), ready.set()))
            self.assertTrue(ready.wait(30.0), "no latched /map from map_server")
            sub.unregister()
            grid, spec = from_occupancy_grid(got[0])
            np.testing.assert_array_equal(grid, GRID)
            self.assertEqual(spec, SPEC)
            self.assertEqual(got[0].header.frame_id, "map")
            rospy.wait_for_service("static_map", 10.0)
            served = rospy.ServiceProxy("static_map", GetMap)().map
            np.testing.assert_array_equal(from_occupancy_grid(served)[0], GRID)
            out = self.tmp / "copy"
            saver = subprocess.run(
                ["rosrun", "tb_slam", "map_saver", "-f", str(out), "--binary", "--unknown", "occupied"],
                capture_output=True,
                text=True,
                timeout=60,
            )
            self.assertEqual(saver.returncode, 0, saver.stderr)
            self.assertEqual((out.with_suffix(".pgm")).read_bytes(), (self.tmp / "room.pgm").read_bytes())
            self.assertEqual(
                yaml.safe_load(out.with_suffix(".yaml").read_text())["origin"], [SPEC.origin_x, SPEC.origin_y, 0.0]
            )
            binary = load_map(self.tmp / "copy_binary.yaml").grid
            self.assertEqual(int((binary == 100).sum()), int((GRID != 0).sum()))  # unknown counted as occupied
        finally:
            server.terminate()
            server.wait(10)

    def test_bad_map_files_are_one_clear_line(self) -> None:
        cases = {
            "no_image.yaml": ({"resolution": 0.05, "origin": [0, 0, 0]}, "field 'image' is missing"),
            "bad_res.yaml": ({"image": "room.pgm", "resolution": "fine", "origin": [0, 0, 0]}, "'resolution'"),
            "gone.yaml": ({"image": "gone.pgm", "resolution": 0.05, "origin": [0, 0, 0]}, "no such file"),
            "rotated.yaml": ({"image": "room.pgm", "resolution": 0.05, "origin": [0, 0, 0.5]}, "rotated origin"),
        }
        for name, (meta, message) in cases.items():
            (self.tmp / name).write_text(yaml.safe_dump(meta))
            proc = self._serve(self.tmp / name, name.split(".")[0])
            _, err = proc.communicate(timeout=60)
            self.assertEqual(proc.returncode, 2, err)
            self.assertIn(message, err)
            self.assertIn(name, err)
            self.assertNotIn("Traceback", err)
        (self.tmp / "broken.yaml").write_text("image: [")
        proc = self._serve(self.tmp / "broken.yaml", "broken")
        _, err = proc.communicate(timeout=60)
        self.assertEqual(proc.returncode, 2, err)
        self.assertIn("not valid YAML", err)


if __name__ == "__main__":
    rostest.rosrun("tb_slam", "map_server", TestMapServer)
