"""nav_msgs <-> numpy grids, for the nodes and tools that take maps from ROS."""

from __future__ import annotations

import numpy as np
from nav_msgs.msg import MapMetaData, OccupancyGrid

from tb_slam.grid import GridSpec


def to_occupancy_grid(grid: np.ndarray, spec: GridSpec, frame_id: str, stamp, load_time=None) -> OccupancyGrid:
    info = MapMetaData()
    info.map_load_time = stamp if load_time is None else load_time
    info.resolution = spec.resolution
    info.width, info.height = spec.width, spec.height
    info.origin.position.x, info.origin.position.y = spec.origin_x, spec.origin_y
    info.origin.orientation.w = 1.0
    msg = OccupancyGrid(info=info, data=np.asarray(grid, dtype=np.int8).ravel().tolist())
    msg.header.frame_id = frame_id
    msg.header.stamp = stamp
    return msg


def from_occupancy_grid(msg: OccupancyGrid, where: str = "map") -> tuple[np.ndarray, GridSpec]:
    """(grid [row = y, column = x], spec); an inconsistent or rotated grid is a ValueError naming the field."""
    info = msg.info
    with np.errstate(over="ignore", under="ignore"):
        resolution32 = np.float32(info.resolution)  # what the message carries
    if not (resolution32 > 0 and np.isfinite(resolution32)):
        raise ValueError(f"{where}: info.resolution: expected a float32 > 0, got {info.resolution}")
    if info.width == 0 or info.height == 0:
        raise ValueError(
            f"{where}: info.width, info.height: expected a non-empty map, got {info.width} x {info.height}"
        )
    if len(msg.data) != info.width * info.height:
        raise ValueError(
            f"{where}: data: expected width x height = {info.width} x {info.height} = {info.width * info.height} "
            f"cells, got {len(msg.data)}"
        )
    q = info.origin.orientation
    if abs(q.z) > 1e-6 or abs(q.x) > 1e-6 or abs(q.y) > 1e-6:
        raise ValueError(f"{where}: info.origin.orientation: rotated map origins are not supported, got {q}")
    o = info.origin.position
    if not (np.isfinite(o.x) and np.isfinite(o.y)):
        raise ValueError(f"{where}: info.origin.position: expected finite, got ({o.x}, {o.y})")
    grid = np.asarray(msg.data, dtype=np.int8).reshape(info.height, info.width)
    # The message carries float32: 0.05 arrives as 0.0500000007; take the shortest decimal that is that float32.
    resolution = float(str(resolution32))
    return grid, GridSpec(o.x, o.y, resolution, info.width, info.height)
