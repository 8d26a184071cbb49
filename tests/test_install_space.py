"""`catkin_make install` gives a workspace that works alone: built into a temporary folder from an environment that
knows nothing of this checkout, it trains through train.launch and analyses the run, finding every world, config,
message definition and launch file through the install space."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
VENV_BIN = Path(sys.executable).parent  # the workspace venv: torch and the pinned Python packages


def clean_env(tmp: Path, **extra: str) -> dict[str, str]:
    """No devel space, no ROS_PACKAGE_PATH, no PYTHONPATH of this checkout: only Debian's ROS and the venv."""
    return {
        "HOME": str(tmp),
        "PATH": f"{VENV_BIN}:/usr/bin:/bin",
        "ROS_HOME": str(tmp / "ros_home"),
        "NUMBA_CACHE_DIR": str(tmp / "numba"),
        "LANG": "C.UTF-8",
        **extra,
    }


@pytest.fixture(scope="module")
def install(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("install_space")
    build = subprocess.run(
        [
            "catkin_make",
            "--source",
            str(ROOT / "src"),
            "--build",
            str(tmp / "build"),
            f"-DCATKIN_DEVEL_PREFIX={tmp / 'devel'}",
            f"-DCMAKE_INSTALL_PREFIX={tmp / 'install'}",
            "-DCMAKE_BUILD_TYPE=Release",
            f"-DPYTHON_EXECUTABLE={VENV_BIN / 'python3'}",
            "-DCATKIN_ENABLE_TESTING=OFF",
            "install",
        ],
        cwd=tmp,
        env=clean_env(tmp),
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    return tmp


def in_install(install: Path, script: str, timeout: float = 300) -> subprocess.CompletedProcess:
    port = "11493"
    env = clean_env(install, ROS_MASTER_URI=f"http://127.0.0.1:{port}", ROS_IP="127.0.0.1")
    work = install / "work"
    work.mkdir(exist_ok=True)
    return subprocess.run(
        ["bash", "-c", f"set -e; source {install / 'install/setup.bash'}; {script}"],
        cwd=work,  # not the checkout: nothing is found through the current directory
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def test_the_install_space_knows_only_itself(install):
    proc = in_install(
        install,
        "echo $ROS_PACKAGE_PATH; rospack find tb_stage_sim; "
        "python -c 'import tb_bringup, tb_common, tb_dql_agent, tb_slam, tb_stage_sim, tb_msgs.msg as m; "
        "print(*(x.__file__ for x in (tb_bringup, tb_common, tb_dql_agent, tb_slam, tb_stage_sim, m)))'",
    )
    assert proc.returncode == 0, proc.stderr
    assert str(ROOT) not in proc.stdout, proc.stdout
    for line in proc.stdout.split()[1:]:
        assert line.startswith(str(install / "install")), proc.stdout


def test_training_through_train_launch_and_analysis_from_the_install_space(install):
    run = install / "run"
    proc = in_install(
        install,
        f"roslaunch -p 11493 tb_bringup train.launch episodes:=2 out:={run}",
    )
    assert (run / "metrics.csv").is_file(), proc.stdout[-3000:] + proc.stderr[-3000:]
    assert len((run / "metrics.csv").read_text().splitlines()) == 3  # header + 2 episodes
    assert (run / "checkpoint.pt").is_file()
    proc = in_install(install, f"python -m tb_bringup.analyze {run} -o {install / 'analysis'}")
    assert proc.returncode == 0, proc.stderr
    assert "| Dynamic ε (ours) | 1 | 2 |" in proc.stdout, proc.stdout
    assert (install / "analysis" / "fig4.png").read_bytes()[:4] == b"\x89PNG"
    # the in-process trainer finds its default configs and worlds through the install space too
    proc = in_install(
        install, f"python -m tb_bringup.train --episodes 1 --world maze_physical --out {install / 'inproc'} --quiet"
    )
    assert proc.returncode == 0, proc.stderr
    assert "episodes=1" in proc.stdout
