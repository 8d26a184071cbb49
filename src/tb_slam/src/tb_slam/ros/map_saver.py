"""Save the next map on /map in map_server's format (like map_server's map_saver): map_saver -f BASE [--binary].

--binary also writes BASE_binary.pgm/.yaml: the DWA's 0/1 grid (black = occupied), unknown cells per --unknown."""

from __future__ import annotations

import argparse
import sys
import threading
import time

import rospy
from nav_msgs.msg import OccupancyGrid

from tb_common.ros.graph import node_alive
from tb_slam.config import UNKNOWN_POLICIES
from tb_slam.grid import binary
from tb_slam.mapio import MapFileError, save_map
from tb_slam.ros.msg_conversion import from_occupancy_grid


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-f", "--file", default="map", help="output base name (BASE.yaml + BASE.pgm)")
    parser.add_argument("--topic", default="map")
    parser.add_argument("--timeout", type=float, default=30.0, help="wall seconds to wait for a map")
    parser.add_argument("--occupied-thresh", type=float, default=0.65)
    parser.add_argument("--free-thresh", type=float, default=0.196)
    parser.add_argument("--binary", action="store_true", help="also write the 0/1 grid")
    parser.add_argument("--after-node", default="", help="save the latest map once this node has exited")
    parser.add_argument("--unknown", choices=UNKNOWN_POLICIES, default="free", help="unknown cells in the 0/1 grid")
    args = parser.parse_args(rospy.myargv(sys.argv)[1:])
    rospy.init_node("map_saver", anonymous=True)
    got = threading.Event()
    holder: list[OccupancyGrid] = []

    def on_map(msg: OccupancyGrid) -> None:
        holder[:] = [msg]
        got.set()

    rospy.Subscriber(args.topic, OccupancyGrid, on_map, queue_size=1)
    if args.after_node:
        seen, started = False, time.monotonic()
        while not rospy.is_shutdown():
            if node_alive(args.after_node, rospy.get_name()):
                seen = True
            elif seen or time.monotonic() - started > args.timeout:
                break  # gone (or never came): the run it was waiting for is over
            time.sleep(0.5)
    if not got.wait(args.timeout):
        print(f"map_saver: no map on {rospy.resolve_name(args.topic)} within {args.timeout} s", file=sys.stderr)
        return 1
    try:
        grid, spec = from_occupancy_grid(holder[0], rospy.resolve_name(args.topic))
        yaml_path, image_path = save_map(args.file, grid, spec, args.occupied_thresh, args.free_thresh)
        print(f"map_saver: wrote {yaml_path} and {image_path} ({spec.width} x {spec.height} at {spec.resolution} m)")
        if args.binary:
            occupied = binary(grid, args.unknown, round(args.occupied_thresh * 100)).astype("int8") * 100
            base = f"{args.file}_binary"
            yaml_path, image_path = save_map(base, occupied, spec, args.occupied_thresh, args.free_thresh)
            print(f"map_saver: wrote {yaml_path} and {image_path} (0/1 grid, unknown cells {args.unknown})")
    except (MapFileError, ValueError) as exc:
        print(f"map_saver: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
