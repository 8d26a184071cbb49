import math

import numpy as np
import pytest

from tb_stage_sim.config import LidarConfig, SimConfig
from tb_stage_sim.driver import MAZE_TOUR, WaypointFollower
from tb_stage_sim.render import main, read_trajectory_csv, render_world, scan_points
from tb_stage_sim.simulator import Simulator


def test_scripted_tour_of_the_maze_without_collision(maze):
    sim = Simulator(maze)
    follower = WaypointFollower(MAZE_TOUR)
    for _ in range(2000):
        if follower.done:
            break
        p = sim.pose
        assert not sim.step(*follower.command(p.x, p.y, p.yaw)).collided
    assert follower.done
    assert math.hypot(sim.pose.x - MAZE_TOUR[-1][0], sim.pose.y - MAZE_TOUR[-1][1]) < 0.1


def test_scan_points_lie_on_the_walls(arena):
    sim = Simulator(arena, SimConfig())
    sim.step(0.2, 0.7)
    p = sim.pose
    xs, ys = scan_points((p.x, p.y, p.yaw), sim.scan(), LidarConfig())
    on_wall = np.isclose(np.maximum(np.abs(xs), np.abs(ys)), 2.0, atol=1e-5)
    assert len(xs) == 360 and on_wall.all()


def test_render_png(tmp_path, maze):
    sim = Simulator(maze)
    out = render_world(
        maze,
        tmp_path / "m.png",
        trajectory=[(0, 0), (0.5, 0.5)],
        goals=[(2, 2)],
        robot=(0.0, 0.0, 0.0),
        scan=sim.scan(),
    )
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_render_cli_and_csv_errors(tmp_path, capsys):
    csv = tmp_path / "t.csv"
    csv.write_text("t,x,y\n0,0,0\n1,0.5,0.2\n")
    assert read_trajectory_csv(csv) == [(0.0, 0.0), (0.5, 0.2)]
    assert main(["arena_4x4", "-o", str(tmp_path / "a.png"), "--trajectory", str(csv), "--goal", "1,1"]) == 0
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y\n0,zero\n")
    assert main(["arena_4x4", "-o", str(tmp_path / "b.png"), "--trajectory", str(bad)]) == 2
    assert "bad.csv: line 2: expected numbers" in capsys.readouterr().err
    assert main(["nowhere", "-o", str(tmp_path / "c.png")]) == 2


def test_follower_needs_waypoints():
    with pytest.raises(ValueError, match="at least one waypoint"):
        WaypointFollower([])
