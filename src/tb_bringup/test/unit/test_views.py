import math

import numpy as np
import pytest
from PIL import Image
from rosbags.rosbag1 import Writer
from rosbags.typesys import get_types_from_msg

from tb_bringup import views
from tb_bringup.bags import BagError, tb_typestore
from tb_stage_sim.config import SimConfig
from tb_stage_sim.raster import rasterize
from tb_stage_sim.simulator import Simulator
from tb_stage_sim.world import load_world


def _recorded_bag(path, episodes=2, steps=12, assist=False, correction=None):
    """The simulator core driven in arcs, its /odom, /scan, /goal and per-episode metrics in a bag; with `assist`,
    also the world's raster on /map, the arbiter's /dwa/state (the DWA drives from step 6 on) and its arcs; with
    `correction(step)`, SLAM's map -> odom on /tf at every step."""
    store = tb_typestore()
    store.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"))
    types = store.types
    sim = Simulator(load_world("arena_4x4"), SimConfig())

    def header(t):
        return types["std_msgs/msg/Header"](
            seq=0, stamp=types["builtin_interfaces/msg/Time"](sec=t // 10**9, nanosec=t % 10**9), frame_id="odom"
        )

    def pose(x, y, yaw):
        q = types["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=math.sin(yaw / 2), w=math.cos(yaw / 2))
        point = types["geometry_msgs/msg/Point"](x=x, y=y, z=0.0)
        return types["geometry_msgs/msg/Pose"](position=point, orientation=q)

    with Writer(path) as w:
        c = {
            name: w.add_connection(name, kind, typestore=store)
            for name, kind in [
                ("/odom", "nav_msgs/msg/Odometry"),
                ("/scan", "sensor_msgs/msg/LaserScan"),
                ("/goal", "geometry_msgs/msg/PoseStamped"),
                ("/dql/episode_metrics", "tb_msgs/msg/EpisodeMetrics"),
            ]
            + (
                [
                    ("/map", "nav_msgs/msg/OccupancyGrid"),
                    ("/dwa/state", "tb_msgs/msg/ArbiterState"),
                    ("/dwa/candidates", "tb_msgs/msg/DwaCandidates"),
                ]
                if assist
                else []
            )
            + ([("/tf", "tf2_msgs/msg/TFMessage")] if correction else [])
        }
        if assist:
            grid, (ox, oy) = rasterize(load_world("arena_4x4"), 0.05)
            t0 = sim.time_ns
            info = types["nav_msgs/msg/MapMetaData"](
                map_load_time=header(t0).stamp, resolution=0.05, width=grid.shape[1], height=grid.shape[0],
                origin=pose(ox, oy, 0.0),
            )  # fmt: skip
            grid_msg = types["nav_msgs/msg/OccupancyGrid"](header=header(t0), info=info, data=grid.ravel())
            w.write(c["/map"], t0, store.serialize_ros1(grid_msg, "nav_msgs/msg/OccupancyGrid"))
        for e in range(episodes):
            sim.reset()
            t = sim.time_ns + 1
            goal = types["geometry_msgs/msg/PoseStamped"](header=header(t), pose=pose(1.0, 0.5 * e, 0.0))
            w.write(c["/goal"], t, store.serialize_ros1(goal, "geometry_msgs/msg/PoseStamped"))
            for _ in range(steps):
                sim.step(0.15, 0.5)
                t = sim.time_ns
                o = sim.odom_pose
                cov = np.zeros(36)
                twist = types["geometry_msgs/msg/TwistWithCovariance"](
                    twist=types["geometry_msgs/msg/Twist"](
                        linear=types["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                        angular=types["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                    ),
                    covariance=cov,
                )
                odom = types["nav_msgs/msg/Odometry"](
                    header=header(t),
                    child_frame_id="base_footprint",
                    pose=types["geometry_msgs/msg/PoseWithCovariance"](pose=pose(o.x, o.y, o.yaw), covariance=cov),
                    twist=twist,
                )
                w.write(c["/odom"], t, store.serialize_ros1(odom, "nav_msgs/msg/Odometry"))
                scan = types["sensor_msgs/msg/LaserScan"](
                    header=header(t), angle_min=0.0, angle_max=2 * math.pi, angle_increment=2 * math.pi / 360,
                    time_increment=0.0, scan_time=0.2, range_min=0.12, range_max=3.5,
                    ranges=sim.scan().astype("float32"), intensities=np.zeros(0, dtype=np.float32),
                )  # fmt: skip
                w.write(c["/scan"], t, store.serialize_ros1(scan, "sensor_msgs/msg/LaserScan"))
                if correction:
                    x, y, yaw = correction(t)
                    p = pose(x, y, yaw)
                    tf = types["geometry_msgs/msg/TransformStamped"](
                        header=types["std_msgs/msg/Header"](seq=0, stamp=header(t).stamp, frame_id="map"),
                        child_frame_id="odom",
                        transform=types["geometry_msgs/msg/Transform"](
                            translation=types["geometry_msgs/msg/Vector3"](x=x, y=y, z=0.0), rotation=p.orientation
                        ),
                    )
                    msg = types["tf2_msgs/msg/TFMessage"](transforms=[tf])
                    w.write(c["/tf"], t, store.serialize_ros1(msg, "tf2_msgs/msg/TFMessage"))
                if assist:
                    k = (t - 1) // 200_000_000 % steps
                    state = types["tb_msgs/msg/ArbiterState"](
                        header=header(t), controller=1 if k >= 5 else 0, closest_obstacle=1.0,
                        dqn_cmd=twist.twist, cmd=twist.twist, takeovers=0, dwa_steps=0, dqn_steps=0, reason="",
                    )  # fmt: skip
                    w.write(c["/dwa/state"], t, store.serialize_ros1(state, "tb_msgs/msg/ArbiterState"))
                    cands = types["tb_msgs/msg/DwaCandidates"](
                        header=header(t), start=types["geometry_msgs/msg/Pose2D"](x=o.x, y=o.y, theta=o.yaw),
                        horizon=1.7, v=np.array([0.2, 0.2, 0.1], dtype=np.float32),
                        w=np.array([-1.0, 0.0, 1.0], dtype=np.float32), admissible=np.array([True, True, False]),
                            heading=np.array([0.2, 0.9, 0.5], dtype=np.float32),
                            clearance=np.array([0.8, 0.6, 0.0], dtype=np.float32),
                            velocity=np.array([0.9, 0.9, 0.5], dtype=np.float32),
                            score=np.array([0.3, 1.0, 0.0], dtype=np.float32),
                        best=1, target=types["geometry_msgs/msg/Point"](x=1.0, y=0.0, z=0.0),
                    )  # fmt: skip
                    w.write(c["/dwa/candidates"], t, store.serialize_ros1(cands, "tb_msgs/msg/DwaCandidates"))
            cls = types["tb_msgs/msg/EpisodeMetrics"]
            fields = {n: 0 for n in cls.__dataclass_fields__ if n != "header" and not n.startswith("__")}
            fields.update(episode=e + 1, collision=False, timeout=True, epsilon=0.5, goal_rate=0.0, goal_rate_trend=0.0)
            fields.update(decision="keep", episode_return=0.0, loss=0.0, method="dynamic")
            w.write(
                c["/dql/episode_metrics"], t, store.serialize_ros1(cls(header=header(t), **fields), cls.__msgtype__)
            )
    return path


def test_frames_and_gif_of_one_episode(tmp_path):
    bag = _recorded_bag(tmp_path / "run.bag")
    rec = views.read_recording(bag)
    frames = views.episode_frames(rec, 2, every=4)
    assert [len(f.trajectory) for _, f in frames] == [1, 5, 9, 12]  # every 4th scan and the last
    assert frames[-1][1].goal == (1.0, 0.5)  # the goal of episode 2, not episode 1's
    assert all(f.candidates is None and f.occupancy is None for _, f in frames)
    out = tmp_path / "ep2"
    args = [str(bag), "--world", "arena_4x4", "--episode", "2", "--every", "4", "-o", str(out), "--gif"]
    assert views.main(args) == 0
    assert len(list(out.glob("frame_*.png"))) == 4
    with Image.open(out / "episode.gif") as gif:
        assert gif.n_frames == 4


def test_the_pose_is_odometry_corrected_by_the_recorded_map_to_odom(tmp_path):
    def correction(t):  # SLAM's correction grows during the run, as odometry drifts
        return (0.3 + 1e-10 * t, -0.2, 0.4)

    bag = _recorded_bag(tmp_path / "slam.bag", correction=correction)
    plain = views.episode_frames(views.read_recording(_recorded_bag(tmp_path / "odom.bag")), 1)
    frames = views.episode_frames(views.read_recording(bag), 1)
    assert len(frames) == len(plain) == 12
    for (t, f), (_, p) in zip(frames, plain, strict=True):
        x, y, yaw = correction(t)
        c, s = math.cos(yaw), math.sin(yaw)
        ox, oy, oyaw = p.pose
        assert f.pose[:2] == pytest.approx((x + c * ox - s * oy, y + s * ox + c * oy), abs=1e-9)
        assert math.remainder(f.pose[2] - (oyaw + yaw), 2 * math.pi) == pytest.approx(0.0, abs=1e-9)
        assert f.trajectory[-1] == f.pose[:2]


def _pixels_near(png, rgb, tol=0.08) -> int:
    image = np.asarray(Image.open(png).convert("RGB"), dtype=float) / 255.0
    return int((np.abs(image - np.asarray(rgb)).max(axis=2) < tol).sum())


ORANGE, PURPLE = (1.0, 0.498, 0.055), (0.580, 0.404, 0.741)  # matplotlib's tab:orange and tab:purple


def test_assisted_episode_draws_map_arcs_and_takeovers(tmp_path, capsys):
    bag = _recorded_bag(tmp_path / "run.bag", episodes=2, steps=12, assist=True)
    rec = views.read_recording(bag)
    assert rec.missing == []
    frames = views.episode_frames(rec, 2, every=1)
    before, after = frames[3][1], frames[-1][1]
    assert before.candidates is None and before.takeovers == []  # the DQN drives: no arcs, no takeover yet
    assert after.candidates is not None and after.candidates.best == 1
    assert len(after.takeovers) == 1  # one DQN -> DWA switch in episode 2 (episode 1's is not carried over)
    assert after.occupancy is not None and after.occupancy.grid.shape[0] > 10
    # On the bag's own map (no --world), the chosen arc and the takeover mark are drawn.
    out = tmp_path / "ep2"
    assert views.main([str(bag), "--episode", "2", "--every", "11", "-o", str(out)]) == 0
    last = sorted(out.glob("frame_*.png"))[-1]
    assert _pixels_near(last, ORANGE) > 20 and _pixels_near(last, PURPLE) > 5
    first = sorted(out.glob("frame_*.png"))[0]
    assert _pixels_near(first, ORANGE) == 0


def test_a_bag_without_map_needs_a_world(tmp_path, capsys):
    bag = _recorded_bag(tmp_path / "run.bag", episodes=1, steps=3)
    assert views.main([str(bag), "--episode", "1", "-o", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert "has no /map: drawn without that layer" in err and "name the world (--world)" in err


def test_an_episode_outside_the_bag_is_one_clear_line(tmp_path, capsys):
    bag = _recorded_bag(tmp_path / "run.bag", episodes=1, steps=3)
    assert views.main([str(bag), "--episode", "4", "-o", str(tmp_path / "x")]) == 2
    assert "episode: expected 1..1 (episodes in the bag), got 4" in capsys.readouterr().err
    with pytest.raises(BagError):
        views.episode_frames(views.read_recording(bag), 0)


def test_controller_names_are_the_messages_constants_and_old_bags_names_pass():
    from tb_bringup.views import CONTROLLER_NAMES, controller_name
    from tb_msgs.msg import ArbiterState

    for i, name in enumerate(CONTROLLER_NAMES):
        assert getattr(ArbiterState, name.upper()) == i
    assert controller_name("dwa") == "dwa"  # a bag recorded when the controller was a string
    assert controller_name(9) == "controller 9"
