"""The agent's side of the ROS graph, made from its AgentNodeConfig: the publishers, the subscriptions that feed
StreamSync (logging what they drop), the service proxies, the drive_home action client and the tf listener."""

from __future__ import annotations

import rospy
import tf2_ros
from geometry_msgs.msg import PoseStamped, Twist
from nav_msgs.msg import OccupancyGrid, Odometry
from sensor_msgs.msg import LaserScan
from std_srvs.srv import Empty

from tb_common.stamps import Order
from tb_dql_agent.beams import layout_problem
from tb_dql_agent.ros.config import AgentNodeConfig
from tb_dql_agent.ros.env import RosEnv
from tb_dql_agent.ros.map_goals import MapGoals, SamplerFactory
from tb_dql_agent.ros.pose import CorrectedPose, OdometryPose
from tb_dql_agent.ros.reset import DriveHomeReset, NoReset, Reset, ServiceReset
from tb_dql_agent.ros.sync import StreamSync
from tb_msgs.msg import ArbiterState, Collision
from tb_msgs.srv import SetGoal


class ActionDriveHome:
    """actionlib's client for the arbiter's drive_home action, as DriveHomeReset uses it."""

    def __init__(self, name: str):
        import actionlib

        from tb_msgs.msg import DriveHomeAction

        self.client = actionlib.SimpleActionClient(name, DriveHomeAction)
        self._done = (
            actionlib.GoalStatus.SUCCEEDED,
            actionlib.GoalStatus.ABORTED,
            actionlib.GoalStatus.PREEMPTED,
            actionlib.GoalStatus.REJECTED,
            actionlib.GoalStatus.RECALLED,
        )

    def server_up(self) -> bool:
        """actionlib's wait_for_server counts in ROS time, which stands still in lockstep while nothing steps."""
        client = self.client.action_client
        return client.pub_goal.get_num_connections() > 0 and client.result_sub.get_num_connections() > 0

    def wait_for_server(self, timeout: float) -> bool:
        return self.client.wait_for_server(rospy.Duration(timeout))

    def send(self, x: float, y: float) -> None:
        from geometry_msgs.msg import Pose2D

        from tb_msgs.msg import DriveHomeGoal

        self.client.send_goal(DriveHomeGoal(target=Pose2D(x, y, 0.0)))

    def done(self) -> bool:
        return self.client.get_state() in self._done

    def cancel(self) -> None:
        self.client.cancel_goal()

    def result(self) -> object | None:
        return self.client.get_result()


def make_reset(config: AgentNodeConfig) -> Reset:
    if config.reset == "none":
        return NoReset()
    name = config.reset_service
    service = ServiceReset(rospy.ServiceProxy(name, Empty), name) if name else None
    if config.reset == "service":
        if service is None:
            raise ValueError("~reset is 'service' but ~reset_service is empty")
        return service
    # drive: the reset service, if there is one, stays the fallback when the drive fails
    return DriveHomeReset(ActionDriveHome(config.drive_home_action), config.home, service)


class _ScanInput:
    """The /scan subscriber: hands each scan to the streams with the node's clock, says what was dropped."""

    def __init__(self, streams: StreamSync):
        self.streams = streams

    def __call__(self, msg: LaserScan) -> None:
        before = self.streams.scan
        arrival = self.streams.on_scan(msg, rospy.Time.now())
        t = msg.header.stamp.to_sec()
        if arrival is None:
            problem = layout_problem(len(msg.ranges), msg.angle_min, msg.angle_increment)
            rospy.logerr_throttle(5.0, f"/scan: {problem}; message dropped")
        elif arrival is Order.AHEAD:
            # buffered on the connection of a simulator that died, dated on its clock
            rospy.logwarn_throttle(5.0, f"/scan at {t:.3f} is ahead of the clock; dropped")
        elif arrival is Order.LATE:
            rospy.logwarn_throttle(5.0, f"/scan at {t:.3f} out of order; dropped")
        elif arrival is Order.CLOCK_BACK:
            back = (before.header.stamp - msg.header.stamp).to_sec()
            rospy.logwarn(
                f"/scan went back in time by {back:.3f} s (simulator restarted?): the episode is played again"
            )


def _on_odom(streams: StreamSync):
    def on_odom(msg: Odometry) -> None:
        if not streams.on_odom(msg):
            rospy.logwarn_throttle(5.0, "/odom: non-finite pose; message dropped")

    return on_odom


def connect_env(config: AgentNodeConfig, beams: int) -> RosEnv:
    """The RosEnv of this node: what it subscribes to and publishes, by its config."""
    streams = StreamSync(
        beams, bool(config.collision_topic), bool(config.arbiter_state_topic), step_timeout=config.step_timeout
    )
    reset = make_reset(config)
    handles: list[object] = [
        rospy.Subscriber("scan", LaserScan, _ScanInput(streams), queue_size=5, tcp_nodelay=True),
        rospy.Subscriber("odom", Odometry, _on_odom(streams), queue_size=50, tcp_nodelay=True),
    ]
    if config.collision_topic:
        handles.append(
            rospy.Subscriber(config.collision_topic, Collision, streams.on_contact, queue_size=50, tcp_nodelay=True)
        )
    if config.arbiter_state_topic:
        handles.append(
            rospy.Subscriber(
                config.arbiter_state_topic, ArbiterState, streams.on_decision, queue_size=50, tcp_nodelay=True
            )
        )
    # Pose from /odom (simulation), or /odom corrected by tf pose_frame -> odom (e.g. "map" when SLAM runs).
    if config.pose_frame:
        buffer = tf2_ros.Buffer()
        handles.append(tf2_ros.TransformListener(buffer))
        pose = CorrectedPose(buffer, config.pose_frame)
    else:
        pose = OdometryPose()
    return RosEnv(
        streams,
        pose,
        reset,
        rospy.Publisher("cmd_vel", Twist, queue_size=1, tcp_nodelay=True),
        rospy.Publisher("goal", PoseStamped, queue_size=1, latch=True),
        rospy.ServiceProxy(config.set_goal_service, SetGoal) if config.set_goal_service else None,
        goal_frame=config.goals_frame,
        base_frame=config.base_frame,
        stop_timeout=config.stop_timeout,
        handles=handles,
    )


def map_goals(config: AgentNodeConfig, make_sampler: SamplerFactory) -> MapGoals:
    """Goals on the maps of ~goal_map, subscribed."""
    goals = MapGoals(rospy.resolve_name(config.goal_map), make_sampler)
    rospy.Subscriber(config.goal_map, OccupancyGrid, goals.on_map, queue_size=1)
    return goals
