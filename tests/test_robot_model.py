"""One Burger across packages: the simulator's wheel limit (tb_common.burger) and the DWA's (dwa.yaml) are the same
firmware figure, and the DWA's keep-out holds ROBOTIS's footprint polygon, so the disc it checks is the stricter."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from tb_common import burger

ROOT = Path(__file__).resolve().parents[1]
DWA = yaml.safe_load((ROOT / "src/tb_dwa_assist/config/dwa.yaml").read_text())
# costmap_common_params_burger.yaml (turtlebot3_navigation): the body sits behind base_footprint
FOOTPRINT = [(-0.105, -0.105), (-0.105, 0.105), (0.041, 0.105), (0.041, -0.105)]


def test_the_wheel_limit_is_the_firmware_one_everywhere():
    # 265 x 0.229 rpm (BURGER_DXL_LIMIT_MAX_VELOCITY) on a 0.033 m wheel
    assert burger.MAX_WHEEL == pytest.approx(0.2097, abs=1e-4)
    assert DWA["robot"]["max_wheel"] == pytest.approx(burger.MAX_WHEEL, abs=1e-4)
    assert DWA["robot"]["wheel_separation"] == burger.WHEEL_SEPARATION
    launch = (ROOT / "src/tb_stage_sim/launch/sim.launch").read_text()
    assert f'name="sim/max_wheel_speed" value="{DWA["robot"]["max_wheel"]}"' in launch


def test_the_keep_out_disc_holds_robotis_footprint():
    # The DWA keeps sensor_clearance around the LiDAR clear; every corner of the polygon lies inside that disc, so
    # checking the polygon as well would never refuse an arc the disc admits (docs/method.md).
    lidar_x = DWA["sensor_x"]
    farthest = max(math.hypot(x - lidar_x, y) for x, y in FOOTPRINT)
    assert farthest == pytest.approx(0.128, abs=1e-3)
    assert farthest < DWA["sensor_clearance"]
