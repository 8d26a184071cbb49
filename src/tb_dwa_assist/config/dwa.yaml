# DWA arbiter parameters. planner: the paper's Table 2 (ROS's stock DWA defaults); robot: what a TurtleBot3 Burger
# can execute. Samples are drawn from the intersection, so no command exceeds the robot (docs/method.md).
takeover_distance: 0.17    # m: the DWA drives when the closest scan return is this close (paper §3.4)
takeover_lookahead: 0.0    # s: also when the DQN's command would bring the closest return that close this soon (0: paper)
release_margin: 0.05       # m: it hands back once the closest return is beyond takeover_distance + this (0.22 m) ...
release_scans: 2           # ... for this many scans in a row (one noisy minimum above it is not enough)
max_assist_steps: 50       # after this many DWA steps (10 s) it hands back on the paper's rule alone (0: never)
takeover_target: goal      # what the DWA steers for in a takeover: goal (the DQN's, paper) | away (from the closest
                           # obstacle: out, and the DQN drives again; docs/method.md)
planner: {min_v: 0.0, max_v: 0.55, max_w: 1.0, acc_v: 2.5, acc_w: 3.2}
robot: {min_v: 0.0, max_v: 0.22, max_w: 2.84, acc_v: 2.5, acc_w: 3.2, max_wheel: 0.2097, wheel_separation: 0.160}
# robot.max_wheel: the OpenCR firmware clamps each wheel to 265 x 0.229 rpm (BURGER_DXL_LIMIT_MAX_VELOCITY) on a
# 0.033 m wheel = 0.2097 m/s; arcs beyond it are not sampled (0: no per-wheel limit; docs/method.md)
period: 0.2                # s: one DQN step
horizon: 1.7               # s of arc simulated per sample
dt: 0.1                    # s between arc samples
v_samples: 20
w_samples: 40
c1: 1.0                    # eq. 3: G = c1 (c2 heading + c3 dist + c4 velocity); Fox et al.'s c2..c4 are 2, 0.2, 0.2
c2: 1.0                    # heading
c3: 1.0                    # clearance at the wall: it fades to 0 as the robot's own gap grows to clearance_cap
c4: 0.2                    # velocity
robot_radius: 0.105        # m: the body disc
sensor_x: -0.032           # m: the LiDAR, forward of base_footprint
sensor_clearance: 0.15     # m kept clear around the LiDAR on the (noisy, conservative) field: see docs/method.md
clearance_cap: 0.3         # m: gaps above this score the same (each arc scores its mean gap ahead of the robot)
inflation: 0.14            # m: A* keeps the robot centre this far from occupied cells
lookahead: 0.4             # m along the A* path
path_clearance: 0.5        # m: A* pays extra for cells closer than this to an obstacle (wide of wall ends)
local_radius: 0.8          # m: half-size of the local obstacle field (arcs reach 0.37 m + radius + cap)
local_resolution: 0.01     # m
occupied_threshold: 65     # OccupancyGrid value from which a cell is occupied (map_server's 0.65)
unknown_cells: free        # free | occupied: GMapping's -1 cells
sensor_timeout: 0.5        # s (sim time): older scan/odom/tf -> zero velocity
wall_timeout: 1.0          # s (wall): no scan/odom (robot mode) or no SLAM map -> odom for this long -> zero velocity
no_sensor_abort: 10.0      # s (wall): drive home gives up (outcome no_sensors) after this long without sensors
map_frame: map
odom_frame: odom
base_frame: base_footprint
home_tolerance: 0.1        # m: drive_home goals with tolerance 0 (the target comes with the goal)
home_timeout: 120.0        # s (sim time)
stuck_time: 3.0            # s without 5 cm of progress -> rotate toward free space
recovery_turn: 1.0         # rad/s
recovery_time: 1.0         # s of turning once stuck
backup_speed: 0.05         # m/s reversing when already inside the clearance (0: never reverse)
escape_gap: 0.05           # m: driving home, recovering (stuck, no admissible arc) this close: first move out
escape_speed: 0.1          # m/s: forward or back, straight or turning, whichever ends farthest out (0: never)
rotate_threshold: 1.0      # rad: driving home, turn in place first when the path is this far off the heading (0: never)
home_sensor_clearance: 0.0  # m kept clear around the LiDAR driving home, when no scan test is judged (0: the body only)
backup_check: 0.4          # s of reversing that must leave the obstacle behind
backup_margin: 0.02        # m beyond the clearance a back-up goes on to, once started
teleop_timeout: 2.0        # s (wall): a teleop/cmd_vel command drives this long, the episode held (e_stop: held still)
sync_to_clock: true        # lockstep: decide on the scan stamped "now" (false on a robot)
