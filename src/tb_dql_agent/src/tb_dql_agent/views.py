"""rviz-free views of a recorded run: frames of one episode (world, trajectory so far, goal, robot and its scan) as
PNGs and an animated GIF, from a bag alone (no ROS needed).

    python -m tb_dql_agent.views runs/ros_dynamic_s0/run.bag --world arena_4x4 --episode 2 --every 5 -o out/ep2 --gif
"""

from __future__ import annotations

import argparse
import bisect
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tb_dql_agent.bags import METRICS_TOPIC, BagError, read_topic
from tb_stage_sim.errors import WorldError
from tb_stage_sim.kinematics import yaw_from_quaternion
from tb_stage_sim.render import render_world
from tb_stage_sim.world import load_world


def _stamp(msg) -> int:
    return msg.header.stamp.sec * 10**9 + msg.header.stamp.nanosec


@dataclass
class Recording:
    poses: list[tuple[int, tuple[float, float, float]]]  # (stamp ns, odometry pose), sorted
    scans: list[tuple[int, np.ndarray]]
    goals: list[tuple[int, tuple[float, float]]]
    episode_ends: list[int]  # stamp of each episode's metrics message


def read_recording(bag: str | Path, odom: str = "/odom", scan: str = "/scan", goal: str = "/goal") -> Recording:
    poses = sorted(
        (_stamp(m), (m.pose.pose.position.x, m.pose.pose.position.y, yaw_from_quaternion(m.pose.pose.orientation)))
        for _, _, m in read_topic(bag, odom)
    )
    scans = sorted(((_stamp(m), np.asarray(m.ranges, dtype=float)) for _, _, m in read_topic(bag, scan)), key=_first)
    goals = sorted((_stamp(m), (m.pose.position.x, m.pose.position.y)) for _, _, m in read_topic(bag, goal))
    ends = sorted(_stamp(m) for _, _, m in read_topic(bag, METRICS_TOPIC))
    return Recording(poses, scans, goals, ends)


def _first(item: tuple) -> int:
    return item[0]


def episode_frames(rec: Recording, episode: int, every: int = 1) -> list[dict]:
    """One frame per `every` scans of episode `episode` (1-based): the pose at the scan's stamp, the trajectory
    of the episode so far, and the goal in force."""
    if not 1 <= episode <= len(rec.episode_ends):
        raise BagError(f"episode: expected 1..{len(rec.episode_ends)} (episodes in the bag), got {episode}")
    start = rec.episode_ends[episode - 2] if episode > 1 else -1
    end = rec.episode_ends[episode - 1]
    stamps = [t for t, _ in rec.poses]
    frames, trajectory = [], []
    scans = [(t, r) for t, r in rec.scans if start < t <= end]
    for k, (t, ranges) in enumerate(scans):
        i = bisect.bisect_right(stamps, t) - 1
        if i < 0:
            continue
        pose = rec.poses[i][1]
        trajectory.append(pose[:2])
        if k % every and k != len(scans) - 1:
            continue
        goal = [g for s, g in rec.goals if s <= t][-1:]  # the goal in force (/goal is latched)
        frames.append({"stamp": t, "pose": pose, "scan": ranges, "trajectory": list(trajectory), "goals": goal})
    return frames


def render_frames(frames: list[dict], world_name: str, out: Path, episode: int) -> list[Path]:
    world = load_world(world_name)
    paths = []
    for n, f in enumerate(frames):
        title = f"{world.name}: episode {episode}, t = {f['stamp'] / 1e9:.1f} s"
        paths.append(
            render_world(
                world,
                out / f"frame_{n:04d}.png",
                trajectory=f["trajectory"],
                goals=f["goals"],
                robot=f["pose"],
                scan=f["scan"],
                title=title,
            )
        )
    return paths


def write_gif(frames: list[Path], path: Path, seconds_per_frame: float = 0.2) -> Path:
    from PIL import Image

    images = [Image.open(p).convert("P", palette=Image.ADAPTIVE) for p in frames]
    images[0].save(
        path, save_all=True, append_images=images[1:], duration=int(seconds_per_frame * 1000), loop=0, optimize=False
    )
    return path


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("bag")
    p.add_argument("--world", default="arena_4x4", help="the world the run was in (drawn under the trajectory)")
    p.add_argument("--episode", type=int, default=1)
    p.add_argument("--every", type=int, default=5, help="one frame per this many scans")
    p.add_argument("-o", "--out", required=True)
    p.add_argument("--gif", action="store_true", help="also write episode.gif")
    args = p.parse_args(argv)
    out = Path(args.out)
    try:
        rec = read_recording(args.bag)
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
