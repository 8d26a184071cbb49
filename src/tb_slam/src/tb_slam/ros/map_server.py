"""Serve a saved map (map_server's YAML + image) on the latched /map and /map_metadata, and the static_map service.

Usage: map_server MAP.yaml, or the ~map_file parameter."""

from __future__ import annotations

import sys
from dataclasses import dataclass

import rospy
from nav_msgs.msg import MapMetaData, OccupancyGrid
from nav_msgs.srv import GetMap, GetMapResponse

from tb_common.config import ConfigError, from_dict
from tb_slam.mapio import MapFileError, load_map
from tb_slam.ros.msg_conversion import to_occupancy_grid


@dataclass(frozen=True)
class MapServerConfig:
    """map_server's private parameters (~name)."""

    map_file: str = ""  # the map YAML, if not given on the command line
    frame_id: str = "map"


def main() -> int:
    argv = rospy.myargv(sys.argv)[1:]
    rospy.init_node("map_server")
    try:
        config = from_dict(MapServerConfig, rospy.get_param("~", {}), source=rospy.get_name(), prefix="~")
    except ConfigError as exc:
        rospy.logfatal(f"map_server: {exc}")
        print(f"map_server: {exc}", file=sys.stderr)
        return 2
    path = argv[0] if argv else config.map_file
    try:
        if not path:
            raise MapFileError("map_server: no map given: pass MAP.yaml or set ~map_file")
        saved = load_map(path)
        if abs(saved.origin_yaw) > 1e-9:
            raise MapFileError(f"{path}: field 'origin': a rotated origin (yaw {saved.origin_yaw}) is not supported")
    except MapFileError as exc:
        rospy.logfatal(str(exc))
        print(str(exc), file=sys.stderr)
        return 2
    frame = config.frame_id
    now = rospy.Time.now()
    msg = to_occupancy_grid(saved.grid, saved.spec, frame, now, load_time=now)
    rospy.Publisher("map", OccupancyGrid, queue_size=1, latch=True).publish(msg)
    rospy.Publisher("map_metadata", MapMetaData, queue_size=1, latch=True).publish(msg.info)
    rospy.Service("static_map", GetMap, lambda _req: GetMapResponse(msg))
    rospy.loginfo(
        "map_server: %s, %d x %d at %.3f m, frame %s",
        path,
        saved.spec.width,
        saved.spec.height,
        saved.spec.resolution,
        frame,
    )
    rospy.spin()
    return 0


if __name__ == "__main__":
    sys.exit(main())
