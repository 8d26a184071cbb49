// Every parameter of the DWA arbiter, with its default, in one place. config/dwa.yaml sets them by these names (the
// nested planner/ and robot/ limits as "planner/max_v"); an unknown name, a wrong type or an out-of-range value is
// an error naming the key, what was expected and what was given.
#pragma once

#include <string>
#include <variant>
#include <vector>

#include "tb_dwa_assist/dwa.hpp"
#include "tb_dwa_assist/grid.hpp"
#include "tb_dwa_assist/takeover.hpp"

namespace tb_dwa_assist {

struct ArbiterParams {
  DwaConfig dwa = defaultDwa();
  double takeover_distance = 0.17;  // m: the DWA drives when the closest scan return is this close (paper §3.4)
  HandBack hand_back;               // when it gives control back (ours: release_margin, release_scans, ...)
  double takeover_lookahead = 0.0;  // s: also take over when the DQN's command would bring the closest return
                                    // within the distance this soon (0: the paper's rule on the scan alone)
  bool takeover_to_goal = true;     // takeover_target: goal (steer for the DQN's goal, the paper's) or away (steer
                                    // away from the closest obstacle: out of the takeover, so the DQN drives again)
  // Map and global path
  double inflation = 0.14;      // m: A* keeps the robot centre this far from occupied cells
  double lookahead = 0.4;       // m along the A* path
  double path_clearance = 0.5;  // m: A* pays extra for cells closer than this to an obstacle
  double local_radius = 0.8;    // m: half-size of the local obstacle field
  double local_resolution = 0.01;
  int occupied_threshold = 65;  // OccupancyGrid value from which a cell is occupied (map_server's 0.65)
  UnknownPolicy unknown_cells = UnknownPolicy::kFree;
  // Sensors
  double sensor_timeout = 0.5;    // s (sim time): older scan/odom/tf -> zero velocity
  double wall_timeout = 1.0;      // s (wall): no scan/odom (robot mode) or no SLAM map -> odom -> zero velocity
  double no_sensor_abort = 10.0;  // s (wall): drive home gives up after this long without sensors
  bool sync_to_clock = true;      // lockstep: decide on the scan stamped "now" (false on a robot)
  std::string map_frame = "map", odom_frame = "odom", base_frame = "base_footprint";
  // Drive home and recovery
  double home_tolerance = 0.1;    // m
  double home_timeout = 120.0;    // s (sim time)
  double stuck_time = 3.0;        // s without 5 cm of progress -> rotate toward free space
  double recovery_turn = 1.0;     // rad/s
  double recovery_time = 1.0;     // s of turning once stuck
  double backup_speed = 0.05;     // m/s reversing when already inside the clearance (0: never reverse)
  double backup_check = 0.4;      // s of reversing that must leave the obstacle behind
  double backup_margin = 0.02;    // m beyond the clearance the back-up goes on to, once started
  double escape_gap = 0.05;       // m: recovering with less gap than this, first move out (escapeCommand)
  double escape_speed = 0.1;      // m/s of that move, forward or back (0: never; turn toward free space only)
  double rotate_threshold = 1.0;  // rad: driving home, turn in place first when the path is this far off (0: never)
  double home_sensor_clearance = 0.0;  // m kept clear around the LiDAR while driving home (0: the body only)
  // A person
  double teleop_timeout = 2.0;  // s (wall): a teleop/cmd_vel command drives (and holds the episode) this long

  // The Burger with its LiDAR disc kept clear: the DQN ends an episode when a scan range drops below its collision
  // distance, measured from the LiDAR 3.2 cm behind the centre; 0.15 m on the field, whose distances read 1.4 cells
  // short, keeps a noisy minimum off 0.13 m (docs/method.md). Heading and clearance weigh the same at a wall (the
  // clearance weight fades with the robot's gap): with Fox's 10:1 the arbiter drove back into the walls it was
  // called to keep the robot off.
  static DwaConfig defaultDwa() {
    DwaConfig c;
    c.footprint.sensor_x = -0.032;
    c.footprint.sensor_radius = 0.15;
    c.c2 = 1.0;
    c.c3 = 1.0;
    return c;
  }
};

// A parameter as YAML or the parameter server gives it.
using ParamValue = std::variant<bool, int, double, std::string>;

// Set one parameter by its name. Throws std::invalid_argument for an unknown name, a wrong type or a value out of
// range, naming the key, the expected and the given value.
void setParam(ArbiterParams& params, const std::string& key, const ParamValue& value);

// The names setParam takes, sorted.
std::vector<std::string> paramNames();

// Checks across parameters (and each value again); throws std::invalid_argument.
void validate(const ArbiterParams& params);

std::string describe(const ParamValue& value);

}  // namespace tb_dwa_assist
