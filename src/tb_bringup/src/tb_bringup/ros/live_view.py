"""rviz-free live view: every ~period wall seconds, the scene of the running graph as a PNG (OUT/live.png, and
OUT/frame_NNNNN.png with ~keep_frames): the map (or the world), this episode's trajectory, the goal, the robot and
its scan, the DWA's arcs and its choice while it drives, and where the arbiter took over."""

from __future__ import annotations

import copy
import sys
import threading
import time
from pathlib import Path

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import LaserScan

from tb_bringup.views import Scene, candidates_of, controller_name
from tb_common.ros.tf import TF_ERRORS, corrected_pose, odometry_pose
from tb_msgs.msg import ArbiterState, DwaCandidates, EpisodeMetrics
from tb_slam.ros.msg_conversion import from_occupancy_grid
from tb_stage_sim.errors import WorldError
from tb_stage_sim.render import Occupancy
from tb_stage_sim.world import load_world


class LiveView:
    def __init__(self) -> None:
        self.out = Path(rospy.get_param("~out"))
        self.period = float(rospy.get_param("~period", 2.0))
        self.keep = bool(rospy.get_param("~keep_frames", False))
        world = rospy.get_param("~world", "")
        self.world = load_world(world) if world else None
        self.pose_frame = rospy.get_param("~pose_frame", "")
        if not self.period > 0:
            raise ValueError(f"~period: expected > 0 s, got {self.period}")
        self.lock = threading.Lock()
        self.scene = Scene()
        self.episode = 0
        self.frames = 0
        if self.pose_frame:
            self.tf_buffer = tf2_ros.Buffer()
            self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=1)
        rospy.Subscriber("odom", Odometry, self.on_odom, queue_size=1)
        rospy.Subscriber("goal", PoseStamped, self.on_goal, queue_size=1)
        rospy.Subscriber("dwa/state", ArbiterState, self.on_state, queue_size=20)
        rospy.Subscriber("dwa/candidates", DwaCandidates, self.on_candidates, queue_size=1)
        rospy.Subscriber("dql/episode_metrics", EpisodeMetrics, self.on_episode, queue_size=10)

    def on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid, spec = from_occupancy_grid(msg, rospy.resolve_name("map"))
        except ValueError as exc:
            rospy.logwarn_throttle(10.0, f"live_view: {exc}; keeping the previous map")
            return
        with self.lock:
            self.scene.occupancy = Occupancy(grid, spec.resolution, (spec.origin_x, spec.origin_y))

    def on_scan(self, msg: LaserScan) -> None:
        with self.lock:
            self.scene.scan = np.asarray(msg.ranges, dtype=float)

    def on_odom(self, msg: Odometry) -> None:
        pose = odometry_pose(msg)
        if not all(np.isfinite(pose)):
            rospy.logwarn_throttle(10.0, "live_view: /odom: non-finite pose skipped")
            return
        if self.pose_frame:
            try:
                t = self.tf_buffer.lookup_transform(self.pose_frame, msg.header.frame_id or "odom", rospy.Time(0))
            except TF_ERRORS:
                return  # no correction yet: nothing to draw in that frame
            pose = corrected_pose(t.transform, msg)
        with self.lock:
            self.scene.pose = pose
            if not self.scene.trajectory or np.hypot(*np.subtract(pose[:2], self.scene.trajectory[-1])) > 0.01:
                self.scene.trajectory.append(pose[:2])

    def on_goal(self, msg: PoseStamped) -> None:
        with self.lock:
            self.scene.goal = (msg.pose.position.x, msg.pose.position.y)

    def on_state(self, msg: ArbiterState) -> None:
        with self.lock:
            self.scene.on_controller(controller_name(msg.controller))

    def on_candidates(self, msg: DwaCandidates) -> None:
        c = candidates_of(msg)
        if len(c.v) != len(c.w) or len(c.v) != len(c.admissible):
            rospy.logwarn_throttle(10.0, "live_view: dwa/candidates: v, w and admissible differ in length; skipped")
            return
        with self.lock:
            self.scene.candidates = c

    def on_episode(self, msg: EpisodeMetrics) -> None:
        with self.lock:
            self.episode = msg.episode
            self.scene.new_episode()

    def render(self) -> Path | None:
        with self.lock:
            scene = copy.deepcopy(self.scene)
            episode = self.episode + 1
        if self.world is None and scene.occupancy is None:
            rospy.logwarn_throttle(30.0, "live_view: no /map yet and no ~world: nothing to draw on")
            return None
        title = f"episode {episode}, t = {rospy.Time.now().to_sec():.1f} s"
        path = scene.render(self.out / "live.png", world=self.world, title=title)
        if self.keep:
            (self.out / f"frame_{self.frames:05d}.png").write_bytes(path.read_bytes())
        self.frames += 1
        return path

    def spin(self) -> None:
        while not rospy.is_shutdown():
            time.sleep(self.period)  # wall time: frames keep coming while lockstep sim time races or stands
            try:
                self.render()
            except (OSError, ValueError) as exc:
                rospy.logerr_throttle(30.0, f"live_view: frame not written: {exc}")


def main() -> int:
    rospy.init_node("live_view")
    try:
        view = LiveView()
    except (WorldError, ValueError, KeyError) as exc:
        rospy.logfatal(f"live_view: {exc}")
        print(f"live_view: {exc}", file=sys.stderr)
        return 2
    view.spin()
    return 0
