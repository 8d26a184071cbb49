"""GMapping-like 2D SLAM for TurtleBot3: a ROS-free Rao-Blackwellized particle filter, map I/O and metrics."""
