"""SLAM runs on a robot: its nodes must import without the simulator installed."""

import os
import subprocess
import sys
from pathlib import Path

PKG = Path(__file__).resolve().parents[2]
# nodes/ executable -> the module whose main it calls
NODES = {
    "slam_node": "tb_slam.ros.slam_node",
    "map_server": "tb_slam.ros.map_server",
    "map_saver": "tb_slam.ros.map_saver",
}


def imports_without_the_simulator(modules: list[str]) -> subprocess.CompletedProcess:
    # None in sys.modules makes any import of tb_stage_sim (or of its submodules) an ImportError.
    code = "import sys\nsys.modules['tb_stage_sim'] = None\n" + "".join(f"import {m}\n" for m in modules)
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, env=dict(os.environ)
    )


def test_slam_nodes_import_without_the_simulator():
    proc = imports_without_the_simulator(sorted(NODES.values()))
    assert proc.returncode == 0, proc.stderr


def test_every_executable_only_calls_its_module_main():
    assert sorted(p.name for p in (PKG / "nodes").iterdir()) == sorted(NODES)
    for executable, module in NODES.items():
        assert f"from {module} import main" in (PKG / "nodes" / executable).read_text(), executable


def test_the_check_sees_an_import_of_the_simulator():
    proc = imports_without_the_simulator(["tb_stage_sim.world"])
    assert proc.returncode != 0 and "tb_stage_sim" in proc.stderr
