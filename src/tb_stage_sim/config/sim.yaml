# Simulator physics and sensor model (loaded into ~sim; see tb_stage_sim/config.py for every field).
control_period: 0.2        # s; one lockstep step, and the LDS-01's 5 Hz scan period
substeps: 10               # collision-checked arcs per period (0.22 m/s -> 4.4 mm per substep)
max_linear: 0.22           # m/s, TurtleBot3 Burger
max_angular: 2.84          # rad/s, TurtleBot3 Burger
robot_radius: 0.105        # m, turtlebot3_navigation costmap robot_radius
max_wheel_speed: 0.0       # m/s per wheel, clamped as the OpenCR firmware (0.2097, wheel_limits:=true); 0: none, as Gazebo
wheel_separation: 0.160    # m
lidar:
  beams: 360
  angle_min: 0.0
  range_min: 0.12
  range_max: 3.5
  mount_x: -0.032          # base_scan in base_footprint (URDF: base_link +0.010 m, base_scan (-0.032, 0, 0.172))
  mount_y: 0.0
  mount_z: 0.182
  base_link_z: 0.010
  noise_std: 0.0           # m
  noise_rel: 0.0           # fraction of range
  no_return: inf           # inf (REP 117) or zero (hls_lfcd_lds_driver)
  scan_time: 0.2
odom_noise:
  linear: 0.0              # relative std of each period's driven distance
  angular: 0.0             # relative std of each period's rotation
