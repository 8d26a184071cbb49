"""The old home of tb_slam.ros.msg_conversion, still imported by tb_bringup's live_view node; new code imports
tb_slam.ros.msg_conversion."""

from tb_slam.ros.msg_conversion import from_occupancy_grid, to_occupancy_grid

__all__ = ["from_occupancy_grid", "to_occupancy_grid"]
