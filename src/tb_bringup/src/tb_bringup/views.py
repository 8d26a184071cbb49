"""rviz-free views: frames of a run (the map or the world, trajectory so far, goal, robot and its scan, the DWA's
arcs and its choice, where the arbiter took over) as PNGs and an animated GIF, from a bag alone (no ROS needed);
the live_view node draws the same scene from a running graph.

    python -m tb_bringup.views runs/ros_dynamic_s0/run.bag --world arena_4x4 --episode 2 --every 5 -o out/ep2 --gif
"""

from __future__ import annotations

import argparse
import bisect
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TypeVar

import numpy as np

from tb_bringup.bags import METRICS_TOPIC, BagError, MissingTopicError, read_topic
from tb_common.se2 import Pose, compose, yaw_from_quaternion
from tb_stage_sim.errors import WorldError
from tb_stage_sim.render import Occupancy, arc_points, render_scene
from tb_stage_sim.world import load_world


@dataclass
class Candidates:
    """The DWA's scored arcs for one command (tb_msgs/DwaCandidates, without ROS)."""

    start: tuple[float, float, float]
    v: np.ndarray
    w: np.ndarray
    admissible: np.ndarray
    best: int
    horizon: float

    def arcs(self) -> tuple[list[tuple[np.ndarray, bool]], np.ndarray | None]:
        arcs = [
            (arc_points(self.start, float(v), float(w), self.horizon), bool(ok))
            for v, w, ok in zip(self.v, self.w, self.admissible, strict=True)
        ]
        chosen = arcs[self.best][0] if 0 <= self.best < len(arcs) else None
        return arcs, chosen


# tb_msgs/ArbiterState's controller constants (DQN=0 ... STOP=5), here by value so that views read bags without
# ROS; bags recorded before they were constants carry the names themselves.
CONTROLLER_NAMES = ("dqn", "dwa", "recovery", "rotate", "drive_home", "stop")


def controller_name(controller: int | str) -> str:
    if isinstance(controller, str):
        return controller
    return CONTROLLER_NAMES[controller] if 0 <= controller < len(CONTROLLER_NAMES) else f"controller {controller}"


@dataclass
class Scene:
    """What one frame shows; the live node and the bag reader fill it the same way."""

    occupancy: Occupancy | None = None
    trajectory: list[tuple[float, float]] = field(default_factory=list)
    goal: tuple[float, float] | None = None
    pose: tuple[float, float, float] | None = None
    scan: np.ndarray | None = None
    candidates: Candidates | None = None
    takeovers: list[tuple[float, float]] = field(default_factory=list)
    controller: str = ""

    def on_controller(self, controller: str) -> None:
        """A DQN -> DWA switch is a takeover, marked where the robot is."""
        if controller == "dwa" and self.controller != "dwa" and self.pose is not None:
            self.takeovers.append(self.pose[:2])
        if controller not in ("dwa", "drive_home"):
            self.candidates = None  # old arcs would be drawn at a robot that moved on
        self.controller = controller

    def new_episode(self) -> None:
        self.trajectory, self.takeovers, self.candidates = [], [], None

    def render(self, out: Path, world=None, title: str | None = None) -> Path:
        arcs, chosen = self.candidates.arcs() if self.candidates is not None else (None, None)
        return render_scene(
            out,
            world=world,
            occupancy=self.occupancy,
            trajectory=self.trajectory,
            goals=[self.goal] if self.goal is not None else None,
            robot=self.pose,
            scan=self.scan,
            arcs=arcs,
            chosen=chosen,
            takeovers=self.takeovers,
            title=title,
        )


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


@dataclass
class Recording:
    poses: list[tuple[int, tuple[float, float, float]]]  # (stamp ns, odometry pose), sorted
    scans: list[tuple[int, np.ndarray]]
    goals: list[tuple[int, tuple[float, float]]]
    episode_ends: list[int]  # stamp of each episode's metrics message
    maps: list[tuple[int, Occupancy]] = field(default_factory=list)
    controllers: list[tuple[int, str]] = field(default_factory=list)  # the arbiter's, per command
    candidates: list[tuple[int, Candidates]] = field(default_factory=list)
    missing: list[str] = field(default_factory=list)  # optional topics the bag does not have
    map_to_odom: list[tuple[int, Pose]] = field(default_factory=list)  # tf map -> odom (SLAM's correction), sorted


def occupancy_of(msg) -> Occupancy:
    info = msg.info
    if len(msg.data) != info.width * info.height:
        raise BagError(f"/map: {len(msg.data)} cells for {info.width} x {info.height}")
    grid = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    return Occupancy(grid, float(info.resolution), (info.origin.position.x, info.origin.position.y))


def candidates_of(msg) -> Candidates:
    return Candidates(
        (msg.start.x, msg.start.y, msg.start.theta),
        np.asarray(msg.v, dtype=float),
        np.asarray(msg.w, dtype=float),
        np.asarray(msg.admissible, dtype=bool),
        int(msg.best),
        float(msg.horizon),
    )


def _optional(bag, topic: str, convert, missing: list[str]) -> list:
    """(stamp, value) of an optional topic, sorted; a bag without it just lacks that layer."""
    try:
        items = [(_stamp(m), convert(m)) for _, _, m in read_topic(bag, topic)]
    except MissingTopicError:
        missing.append(topic)
        return []
    return sorted(items, key=_first)


def read_recording(
    bag: str | Path,
    odom: str = "/odom",
    scan: str = "/scan",
    goal: str = "/goal",
    map_frame: str = "map",
    odom_frame: str = "odom",
) -> Recording:
    """The bag's layers; the robot's pose is /odom corrected by the latest recorded map -> odom, as the live view
    and the agent compose it (the /odom pose alone where the bag has none)."""
    poses = sorted(
        (_stamp(m), (m.pose.pose.position.x, m.pose.pose.position.y, yaw_from_quaternion(m.pose.pose.orientation)))
        for _, _, m in read_topic(bag, odom)
    )
    scans = sorted(((_stamp(m), np.asarray(m.ranges, dtype=float)) for _, _, m in read_topic(bag, scan)), key=_first)
    goals = sorted((_stamp(m), (m.pose.position.x, m.pose.position.y)) for _, _, m in read_topic(bag, goal))
    ends = sorted(_stamp(m) for _, _, m in read_topic(bag, METRICS_TOPIC))
    missing: list[str] = []
    maps = _optional(bag, "/map", occupancy_of, missing)
    controllers = _optional(bag, "/dwa/state", lambda m: controller_name(m.controller), missing)
    candidates = _optional(bag, "/dwa/candidates", candidates_of, missing)
    corrections = _map_to_odom(bag, map_frame, odom_frame)
    return Recording(poses, scans, goals, ends, maps, controllers, candidates, missing, corrections)


def _map_to_odom(bag: str | Path, map_frame: str, odom_frame: str) -> list[tuple[int, Pose]]:
    """Every recorded map -> odom (SLAM's correction on /tf, a static one on /tf_static), sorted by stamp."""
    found: list[tuple[int, Pose]] = []
    for topic in ("/tf", "/tf_static"):
        try:
            for _, _, m in read_topic(bag, topic):
                for t in m.transforms:
                    if t.header.frame_id.lstrip("/") == map_frame and t.child_frame_id.lstrip("/") == odom_frame:
                        tr = t.transform
                        found.append(
                            (_stamp(t), (tr.translation.x, tr.translation.y, yaw_from_quaternion(tr.rotation)))
                        )
        except MissingTopicError:
            pass  # no tf of that kind recorded
    return sorted(found, key=_first)


def _first(item: tuple) -> int:
    return item[0]


V = TypeVar("V")


def _latest(items: Sequence[tuple[int, V]], stamps: list[int], t: int) -> V | None:
    i = bisect.bisect_right(stamps, t) - 1
    return items[i][1] if i >= 0 else None


def episode_frames(rec: Recording, episode: int, every: int = 1) -> list[tuple[int, Scene]]:
    """(stamp, scene) once per `every` scans of episode `episode` (1-based): the pose at the scan's stamp, the
    trajectory and takeovers of the episode so far, the goal in force, the latest map and DWA arcs."""
    if not 1 <= episode <= len(rec.episode_ends):
        raise BagError(f"episode: expected 1..{len(rec.episode_ends)} (episodes in the bag), got {episode}")
    start = rec.episode_ends[episode - 2] if episode > 1 else -1
    end = rec.episode_ends[episode - 1]
    pose_stamps = [t for t, _ in rec.poses]
    m2o_stamps = [t for t, _ in rec.map_to_odom]
    map_stamps = [t for t, _ in rec.maps]
    cand_stamps = [t for t, _ in rec.candidates]
    scene = Scene()
    controllers = iter([(t, c) for t, c in rec.controllers if start < t <= end])
    pending = next(controllers, None)
    frames = []
    scans = [(t, r) for t, r in rec.scans if start < t <= end]
    for k, (t, ranges) in enumerate(scans):
        pose = _latest(rec.poses, pose_stamps, t)
        if pose is None:
            continue
        if rec.map_to_odom:  # before the first correction: the first one (a static map -> odom is stamped late)
            pose = compose(_latest(rec.map_to_odom, m2o_stamps, t) or rec.map_to_odom[0][1], pose)
        scene.pose, scene.scan = pose, ranges
        scene.trajectory.append(pose[:2])
        while pending is not None and pending[0] <= t:  # the arbiter's decisions up to this scan
            scene.on_controller(pending[1])
            pending = next(controllers, None)
        if k % every and k != len(scans) - 1:
            continue
        goal = [g for s, g in rec.goals if s <= t][-1:]  # the goal in force (/goal is latched)
        cand = _latest(rec.candidates, cand_stamps, t)
        frame = Scene(
            occupancy=_latest(rec.maps, map_stamps, t),
            trajectory=list(scene.trajectory),
            goal=goal[0] if goal else None,
            pose=pose,
            scan=ranges,
            # Arcs are drawn only while the DWA drives and only if they answer a recent scan.
            candidates=cand if scene.controller in ("dwa", "drive_home") and cand is not None else None,
            takeovers=list(scene.takeovers),
        )
        frames.append((t, frame))
    return frames


def render_frames(frames: list[tuple[int, Scene]], world_name: str | None, out: Path, episode: int) -> list[Path]:
    world = load_world(world_name) if world_name else None
    if world is None and any(f.occupancy is None for _, f in frames):
        raise BagError("the bag has no /map before every frame: name the world (--world) to draw on")
    paths = []
    for n, (t, f) in enumerate(frames):
        title = f"{world.name if world else 'map'}: episode {episode}, t = {t / 1e9:.1f} s"
        paths.append(f.render(out / f"frame_{n:04d}.png", world=world, title=title))
    return paths


def write_gif(frames: list[Path], path: Path, seconds_per_frame: float = 0.2) -> Path:
    from PIL import Image

    images = [Image.open(p).convert("P", palette=Image.Palette.ADAPTIVE) for p in frames]
    images[0].save(
        path, save_all=True, append_images=images[1:], duration=int(seconds_per_frame * 1000), loop=0, optimize=False
    )
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bag")
    p.add_argument("--world", help="the world the run was in (default: draw on the bag's /map)")
    p.add_argument("--episode", type=int, default=1)
    p.add_argument("--every", type=int, default=5, help="one frame per this many scans")
    p.add_argument("-o", "--out", required=True)
    p.add_argument("--gif", action="store_true", help="also write episode.gif")
    args = p.parse_args(argv)
    out = Path(args.out)
    try:
        rec = read_recording(args.bag)
        for topic in rec.missing:
            print(f"views: {args.bag} has no {topic}: drawn without that layer", file=sys.stderr)
        frames = episode_frames(rec, args.episode, max(1, args.every))
        if not frames:
            raise BagError(f"{args.bag}: episode {args.episode} has no scans with odometry")
        paths = render_frames(frames, args.world, out, args.episode)
    except (BagError, WorldError) as exc:
        print(f"views: {exc}", file=sys.stderr)
        return 2
    print(f"views: {len(paths)} frames in {out}")
    if args.gif:
        print(f"views: wrote {write_gif(paths, out / 'episode.gif')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
