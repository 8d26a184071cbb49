"""GMapping-like SLAM node (slam_gmapping's interface), or localization on a saved map with mode:=localization.

Subscribes /scan and tf odom -> base_footprint; publishes latched /map and /map_metadata, map_binary (the DWA's
0/1 grid, occupied as 100), ~entropy, the dynamic_map service, and tf map -> odom at 20 Hz dated tf_delay ahead.
"""

from __future__ import annotations

import math
import sys
import threading
import time

import numpy as np
import rospy
import tf2_ros
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap, GetMapResponse
from sensor_msgs.msg import LaserScan
from std_msgs.msg import Float64

from tb_common.config import ConfigError
from tb_common.ros.clock import stamp_order
from tb_common.ros.tf import TF_ERRORS, lookup_wall, transform_pose
from tb_common.se2 import compose_array, inverse_array, quaternion_from_yaw, yaw_from_quaternion
from tb_common.stamps import FUTURE_TOLERANCE_NS, Order
from tb_slam.config import SlamNodeConfig, slam_node_config
from tb_slam.gmapping import GridSlam
from tb_slam.grid import binary, cells_from_grid
from tb_slam.ros.msg_conversion import from_occupancy_grid, to_occupancy_grid
from tb_slam.scan import LaserScanError


def pose_of(t: TransformStamped) -> np.ndarray:
    return np.array(transform_pose(t.transform))


class SlamNode:
    def __init__(self, config: SlamNodeConfig) -> None:
        self.node_config = config
        self.mode = config.mode
        self.config = config.slam
        self.map_frame, self.odom_frame, self.base_frame = config.map_frame, config.odom_frame, config.base_frame
        self.tf_delay = rospy.Duration.from_sec(config.tf_delay)
        self.initial_pose = config.initial_pose

        self.lock = threading.Lock()
        self.tf_lock = threading.Lock()  # the scan callback and the 20 Hz loop both publish map -> odom
        self.slam: GridSlam | None = None
        self.static_map: tuple[np.ndarray, object] | None = None
        self.sensor_by_frame: dict[str, tuple[float, float, float]] = {}
        self.beam_count: int | None = None
        self.beam_count_varies = False
        self.last_map_time: rospy.Time | None = None
        self.map_msg: OccupancyGrid | None = None
        # As slam_gmapping: map -> odom is published from the start, identity until the first update (the map
        # origin is where the robot starts). In localization it is also the prior the filter starts from, composed
        # with the odometry of its first scan: the node may start (or respawn) after the robot has moved, and
        # initial_pose is where the robot stood when odometry read zero.
        self.map_to_odom = np.array(self.initial_pose if self.mode == "localization" else (0.0, 0.0, 0.0))
        if self.mode == "localization" and config.saved_pose:
            self.map_to_odom = np.array(config.saved_pose)
            rospy.loginfo("slam: resuming localization from the saved map -> odom %s", list(config.saved_pose))
        self.last_scan_stamp = rospy.Time(0)
        self.last_tf_stamp = rospy.Time(0)
        self.have_transform = True
        self._last_warning: dict[str, float] = {}

        self.tf_buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        self.tf_listener = tf2_ros.TransformListener(self.tf_buffer)
        self.tf_broadcaster = tf2_ros.TransformBroadcaster()
        self.entropy_pub = rospy.Publisher("~entropy", Float64, queue_size=1, latch=True)
        if self.mode == "mapping":
            self.map_pub = rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True)
            self.meta_pub = rospy.Publisher("map_metadata", MapMetaData, queue_size=1, latch=True)
            self.binary_pub = rospy.Publisher("map_binary", OccupancyGrid, queue_size=1, latch=True)
            rospy.Service("dynamic_map", GetMap, self.on_get_map)
        else:
            rospy.Subscriber("map", OccupancyGrid, self.on_map, queue_size=1)
            rospy.Subscriber("initialpose", PoseWithCovarianceStamped, self.on_initial_pose, queue_size=1)
        self.pending: LaserScan | None = None
        self.pending_cv = threading.Condition()
        self.scans_skipped = 0  # superseded by a newer scan before the filter got to them
        threading.Thread(target=self.scan_worker, daemon=True).start()
        rospy.Subscriber("scan", LaserScan, self.on_scan, queue_size=5, buff_size=2**20, tcp_nodelay=True)
        threading.Thread(target=self.publish_loop, daemon=True).start()

    def warn(self, key: str, text: str, period: float = 5.0) -> None:
        """At most one warning per `period` wall seconds and kind of problem (rospy throttles per call site,
        which would hide a second, different problem)."""
        now = time.monotonic()
        if now - self._last_warning.get(key, -math.inf) >= period:
            self._last_warning[key] = now
            rospy.logwarn(text)

    # --- inputs ---------------------------------------------------------------------------------------------------
    def on_map(self, msg: OccupancyGrid) -> None:
        try:
            grid, spec = from_occupancy_grid(msg, "/map")
        except ValueError as exc:
            rospy.logerr(f"slam: {exc} (keeping the previous map)")
            return
        with self.lock:
            self.static_map = (cells_from_grid(grid), spec)
            self.slam = None  # restart on the new map from the current estimate, as amcl does
        rospy.loginfo("slam: localizing on a %d x %d map at %.3f m", spec.width, spec.height, spec.resolution)

    def on_initial_pose(self, msg: PoseWithCovarianceStamped) -> None:
        p = msg.pose.pose
        q = p.orientation
        norm = math.sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w)
        if not (math.isfinite(norm) and norm > 1e-6):
            rospy.logerr(f"slam: /initialpose: orientation: expected a rotation quaternion, got |q| = {norm}")
            return
        pose = (p.position.x, p.position.y, yaw_from_quaternion(q))
        if not all(math.isfinite(v) for v in pose):
            rospy.logerr(f"slam: /initialpose: expected a finite pose, got {pose}")
            return
        # The pose is the robot's at the message's stamp; kept as map -> odom so a late first scan still fits.
        odom_t = self.lookup(self.odom_frame, self.base_frame, msg.header.stamp)
        if odom_t is None:
            odom_t = self.lookup(self.odom_frame, self.base_frame, rospy.Time(0))
        if odom_t is None:
            rospy.logerr(f"slam: /initialpose ignored: no tf {self.odom_frame} -> {self.base_frame} to place it")
            return
        prior = compose_array(np.asarray(pose), inverse_array(pose_of(odom_t)))
        with self.lock, self.tf_lock:
            self.map_to_odom = prior
            self.slam = None
        rospy.loginfo("slam: re-initialised at (%.3f, %.3f, %.3f)", *pose)

    def lookup(self, target: str, source: str, stamp: rospy.Time) -> TransformStamped | None:
        try:
            return lookup_wall(self.tf_buffer, target, source, stamp, self.node_config.tf_timeout)
        except TF_ERRORS as exc:
            self.warn(f"tf {target} {source}", f"slam: no tf {target} -> {source} at {stamp.to_sec():.3f}: {exc}")
            return None

    def sensor_pose(self, frame: str) -> tuple[float, float, float] | None:
        if frame not in self.sensor_by_frame:
            t = self.lookup(self.base_frame, frame, rospy.Time(0))
            if t is None:
                return None
            r = t.transform.rotation
            up = 1.0 - 2.0 * (r.x * r.x + r.y * r.y)  # z of the laser's z axis in the base frame
            if abs(abs(up) - 1.0) > 1e-3:
                self.warn(f"level {frame}", f"slam: laser frame {frame} is not level with {self.base_frame}")
                return None
            if up < 0:
                self.warn(f"upside {frame}", f"slam: upside-down laser frame {frame} is not supported")
                return None
            self.sensor_by_frame[frame] = tuple(pose_of(t))
        return self.sensor_by_frame[frame]

    def on_scan(self, scan: LaserScan) -> None:
        """Keep only the newest scan for the worker: rospy's queue_size drops only among the messages of one socket
        read, so a filter slower than the scans (lockstep runs faster than real time) would otherwise work through
        an ever older backlog — until its scans fall out of the tf buffer."""
        now = rospy.Time.now()
        if stamp_order(scan.header.stamp, None, now) is Order.AHEAD:
            # Each publisher connection has its own thread: scans still buffered from a simulator that died can
            # arrive after its successor's, dated on the old clock.
            self.warn(
                "future",
                f"slam: /scan at {scan.header.stamp.to_sec():.3f} is ahead of the clock ({now.to_sec():.3f}) by more "
                f"than {FUTURE_TOLERANCE_NS / 1e9:.0f} s: dropped (from before a simulator restart?)",
            )
            return
        with self.pending_cv:
            if self.pending is not None:
                self.scans_skipped += 1
            self.pending = scan
            self.pending_cv.notify()

    def scan_worker(self) -> None:
        while not rospy.is_shutdown():
            with self.pending_cv:
                if not self.pending_cv.wait_for(lambda: self.pending is not None, 0.5):
                    continue
                scan, self.pending = self.pending, None
            try:
                self.process_scan(scan)
            except Exception as exc:  # one bad message must not end the node's only worker
                self.warn("worker", f"slam: /scan at {scan.header.stamp.to_sec():.3f} failed: {exc!r}")

    def process_scan(self, scan: LaserScan) -> None:
        arrival = stamp_order(scan.header.stamp, self.last_scan_stamp, check_ahead=False)
        if arrival is Order.LATE:
            self.warn(
                "order",
                f"slam: /scan at {scan.header.stamp.to_sec():.3f} is older than the last one "
                f"({self.last_scan_stamp.to_sec():.3f}): out of order, dropped",
            )
            return
        if arrival is Order.CLOCK_BACK:
            self.restart_after_time_jump(scan.header.stamp)
        self.last_scan_stamp = scan.header.stamp
        frame = scan.header.frame_id or "(empty frame_id)"
        sensor = self.sensor_pose(frame)
        if sensor is None:
            return
        odom_t = self.lookup(self.odom_frame, self.base_frame, scan.header.stamp)
        if odom_t is None:
            return
        odom = pose_of(odom_t)
        with self.lock:
            if self.mode == "localization" and self.static_map is None:
                self.warn("no map", "slam: localization waits for a map on /map")
                return
            if self.slam is None:
                with self.tf_lock:
                    start = compose_array(self.map_to_odom, odom) if self.mode == "localization" else None
                self.slam = GridSlam(
                    self.config,
                    sensor=sensor,
                    seed=self.node_config.seed,
                    static_map=self.static_map,
                    initial_pose=start,
                    keep_trajectory=False,  # hours on a robot: memory must not grow with every update
                )
                if start is not None:
                    rospy.loginfo("slam: localization starts at (%.3f, %.3f, %.3f) in the map frame", *start)
            n = len(scan.ranges)
            if self.beam_count is not None and n != self.beam_count and not self.beam_count_varies:
                rospy.loginfo(  # an LDS-02 does it every scan: said once
                    f"slam: /scan beam count changed from {self.beam_count} to {n} (an LDS-02 changes it every "
                    "scan); beam angles come from each scan's angle_min and angle_increment"
                )
                self.beam_count_varies = True
            self.beam_count = n
            if tuple(self.slam.sensor) != sensor:
                self.slam.sensor = np.asarray(sensor)
            try:
                beams = self.slam.beams(
                    scan.ranges, scan.angle_min, scan.angle_increment, scan.range_min, scan.range_max
                )
                updated = self.slam.process(odom, scan.header.stamp.to_sec(), beams)
            except (LaserScanError, ValueError) as exc:
                self.warn("bad scan", f"slam: /scan at {scan.header.stamp.to_sec():.3f} skipped: {exc}")
                return
            if not updated:
                return
            with self.tf_lock:
                self.map_to_odom = self.slam.map_to_odom()
                self.have_transform = True
            report = self.slam.last_report
            publish_map = self.mode == "mapping" and (
                self.last_map_time is None
                or (scan.header.stamp - self.last_map_time).to_sec() >= self.node_config.map_update_interval
            )
            grid = self.slam.occupancy() if publish_map else None
            spec = self.slam.spec
        if report is not None:
            self.entropy_pub.publish(Float64(report.entropy))
            if report.match_failures == self.config.particles:
                self.warn("match", "slam: scan matching failed for every particle; using odometry")
        self.publish_transform(scan.header.stamp)
        if grid is not None:
            self.last_map_time = scan.header.stamp
            self.publish_map(grid, spec, scan.header.stamp)

    def restart_after_time_jump(self, stamp: rospy.Time) -> None:
        """A restarted simulator starts its clock and odometry again with the robot at its spawn: the filter's
        motion and time would be nonsense, so it starts over (from initial_pose, or a new map)."""
        rospy.logwarn(
            "slam: /scan went back in time by %.3f s (simulator restarted?): restarting the filter%s",
            (self.last_scan_stamp - stamp).to_sec(),
            " from initial_pose" if self.mode == "localization" else " and the map",
        )
        with self.lock, self.tf_lock:
            self.slam = None
            self.last_map_time = None
            self.last_tf_stamp = rospy.Time(0)
            self.map_to_odom = np.array(self.initial_pose if self.mode == "localization" else (0.0, 0.0, 0.0))

    # --- outputs --------------------------------------------------------------------------------------------------
    def publish_map(self, grid: np.ndarray, spec, stamp: rospy.Time) -> None:
        msg = to_occupancy_grid(grid, spec, self.map_frame, stamp)
        self.map_msg = msg
        self.map_pub.publish(msg)
        self.meta_pub.publish(msg.info)
        occupied = binary(grid, self.node_config.unknown_cells) * np.int8(100)
        self.binary_pub.publish(to_occupancy_grid(occupied, spec, self.map_frame, stamp))

    def on_get_map(self, _req) -> GetMapResponse:
        if self.map_msg is None:
            raise rospy.ServiceException("no map yet: the first filter update has not run")
        return GetMapResponse(self.map_msg)

    def publish_transform(self, at: rospy.Time) -> None:
        with self.tf_lock:
            if not self.have_transform:
                return
            now = max(rospy.Time.now(), at)
            if now.is_zero():
                return  # sim time before the first /clock: a transform at 0 would stretch back over the gap
            stamp = now + self.tf_delay
            if stamp <= self.last_tf_stamp and (self.last_tf_stamp - stamp).to_sec() < 1.0:
                return  # tf2 rejects repeated stamps (TF_REPEATED_DATA); much earlier: the clock went back
            self.last_tf_stamp = stamp
            x, y, yaw = self.map_to_odom
        t = TransformStamped()
        t.header.stamp = stamp
        t.header.frame_id, t.child_frame_id = self.map_frame, self.odom_frame
        t.transform.translation.x, t.transform.translation.y = x, y
        qx, qy, qz, qw = quaternion_from_yaw(yaw)
        t.transform.rotation.x, t.transform.rotation.y, t.transform.rotation.z, t.transform.rotation.w = qx, qy, qz, qw
        self.tf_broadcaster.sendTransform(t)

    def publish_loop(self) -> None:
        period, save_period = self.node_config.transform_publish_period, self.node_config.save_pose_period
        if period <= 0:
            return
        last_save = time.monotonic()
        while not rospy.is_shutdown():
            time.sleep(period)  # wall time: keeps publishing while sim time is paused
            try:
                self.publish_transform(rospy.Time.now())
                if self.mode == "localization" and 0 < save_period <= time.monotonic() - last_save:
                    last_save = time.monotonic()
                    self.save_pose()
            except rospy.ROSException:
                return

    def save_pose(self) -> None:
        """The estimate as ~saved_pose on the parameter server, as amcl's save_pose_rate: a respawned node
        (roslaunch respawn keeps the parameter server) resumes from it; slam.launch clears it at each launch."""
        with self.tf_lock:
            if self.slam is None or self.slam.updates == 0:
                return
            pose = [float(v) for v in self.map_to_odom]
        try:
            rospy.set_param("~saved_pose", pose)
        except OSError as exc:  # the master away: keep publishing tf
            self.warn("save pose", f"slam: could not save the pose on the parameter server: {exc}")


def main() -> int:
    rospy.init_node("slam")
    try:
        node = SlamNode(slam_node_config(rospy.get_param("~", {}), source=rospy.get_name(), prefix="~"))
    except (ConfigError, ValueError) as exc:
        rospy.logfatal(f"slam: {exc}")
        print(f"slam: {exc}", file=sys.stderr)
        return 2
    rospy.loginfo(
        "slam: %s with %d particles, map %s -> %s, base %s",
        node.mode,
        node.config.particles,
        node.map_frame,
        node.odom_frame,
        node.base_frame,
    )
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
