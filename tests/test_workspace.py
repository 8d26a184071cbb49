"""Workspace-level checks: set-up is idempotent, the cores import without ROS, the demo runs end to end."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_second_setup_run_installs_nothing():
    proc = subprocess.run(["bash", str(ROOT / "tools/setup.sh")], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert "installing" not in proc.stdout + proc.stderr, proc.stdout


def test_simulator_core_imports_without_ros():
    code = (
        "import sys\n"
        "for name in ('rospy', 'roslib', 'genpy', 'tf2_ros'): sys.modules[name] = None\n"
        "from tb_stage_sim import simulator, world, render, driver\n"
        "sim = simulator.Simulator(world.load_world('arena_4x4'))\n"
        "sim.step(0.1, 0.0); assert len(sim.scan()) == 360\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr


def test_demo_tours_the_maze_and_writes_the_png(tmp_path):
    out = tmp_path / "demo.png"
    env = dict(os.environ, ROS_MASTER_URI="http://127.0.0.1:11471")
    proc = subprocess.run(
        ["roslaunch", "-p", "11471", "tb_stage_sim", "demo.launch", f"out:={out}"],
        capture_output=True,
        text=True,
        timeout=180,
        env=env,
    )
    assert "tour complete" in proc.stdout, proc.stdout[-3000:] + proc.stderr[-3000:]
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_setup_refuses_another_platform_in_one_line(tmp_path):
    os_release = tmp_path / "os-release"
    os_release.write_text('PRETTY_NAME="Ubuntu 20.04.6 LTS"\nID=ubuntu\nVERSION_ID="20.04"\n')
    env = {k: v for k, v in os.environ.items() if k != "TB_ANY_PLATFORM"}
    env["TB_OS_RELEASE"] = str(os_release)
    proc = subprocess.run(["bash", str(ROOT / "tools/setup.sh")], capture_output=True, text=True, env=env, timeout=60)
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Debian 12" in lines[0] and "ubuntu 20.04" in lines[0], proc.stderr
