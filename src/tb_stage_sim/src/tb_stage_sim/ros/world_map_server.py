"""Serve a world's ground-truth raster on /map (latched) until a SLAM map is used; optionally tf map -> odom."""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import MapMetaData, OccupancyGrid
from tf2_msgs.msg import TFMessage

from tb_common.config import constraint, from_dict, positive
from tb_stage_sim.errors import WorldError
from tb_stage_sim.raster import rasterize
from tb_stage_sim.world import load_world


@dataclass(frozen=True)
class WorldMapServerConfig:
    """The server's private parameters (~name)."""

    world: str = "maze_physical"  # a shipped world's name or a world YAML's path
    resolution: float = field(default=0.05, metadata=constraint(positive, "> 0 (m per cell)"))
    frame: str = "map"
    # the static map -> odom at the spawn pose, where the simulator anchors odom; false: SLAM publishes it
    publish_map_to_odom: bool = True
    odom_frame: str = "odom"


def main() -> int:
    rospy.init_node("world_map_server")
    try:
        config = from_dict(WorldMapServerConfig, rospy.get_param("~", {}), source=rospy.get_name(), prefix="~")
        world = load_world(config.world)
        resolution = config.resolution
        grid, (ox, oy) = rasterize(world, resolution)
    except (WorldError, ValueError) as exc:
        rospy.logfatal(f"world_map_server: {exc}")
        print(f"world_map_server: {exc}", file=sys.stderr)
        return 2
    frame = config.frame
    info = MapMetaData()
    info.map_load_time = rospy.Time.now()
    info.resolution = resolution
    info.height, info.width = grid.shape
    info.origin.position.x, info.origin.position.y = ox, oy
    info.origin.orientation.w = 1.0
    msg = OccupancyGrid(info=info, data=grid.ravel().tolist())
    msg.header.frame_id = frame
    msg.header.stamp = rospy.Time.now()
    rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True).publish(msg)
    rospy.Publisher("map_metadata", MapMetaData, queue_size=1, latch=True).publish(info)
    if config.publish_map_to_odom:
        # The simulator anchors odom at the spawn pose; with noise-free odometry this makes map == world.
        sx, sy, syaw = world.spawn
        t = TransformStamped()
        t.header.frame_id, t.child_frame_id = frame, config.odom_frame
        t.transform.translation.x, t.transform.translation.y = sx, sy
        t.transform.rotation.z, t.transform.rotation.w = math.sin(syaw / 2), math.cos(syaw / 2)
        rospy.Publisher("/tf_static", TFMessage, queue_size=1, latch=True).publish(TFMessage([t]))
    rospy.loginfo(
        "world_map_server: %s as a %d x %d map at %.3f m in frame %s", world.name, *grid.shape[::-1], resolution, frame
    )
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
