// A person's say over the arbiter, ahead of every controller: the e-stop holds the robot still until it is released;
// a teleop command drives for `teleop_timeout` s (wall) after it arrived. Either way the DQN's step is held: it did
// not run, and the agent learns nothing from it.
#pragma once

#include <optional>
#include <string>

#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

struct Overrides {
  bool estop = false;              // the latest e_stop message said true
  std::optional<Velocity> teleop;  // the latest teleop command; nothing: none yet
  double teleop_age = 0.0;         // s (wall) since it arrived
};

struct Hold {
  std::string reason;  // ArbiterState.reason
  Velocity cmd;        // what goes to the robot: zero, or the teleop's command
};

// Nothing: no one holds the robot.
std::optional<Hold> holdOf(const Overrides& overrides, double teleop_timeout);

}  // namespace tb_dwa_assist
