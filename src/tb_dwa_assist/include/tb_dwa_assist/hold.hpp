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

// The e_stop and teleop/cmd_vel inputs as they arrive (wall time in s).
class PersonInputs {
 public:
  bool estop(bool pressed);                       // true when this changes the e-stop
  bool teleop(const Velocity& cmd, double wall);  // true for the first teleop command
  bool estopped() const { return estop_; }
  Overrides at(double wall) const { return {estop_, teleop_, teleop_ ? wall - teleop_wall_ : 0.0}; }

 private:
  bool estop_ = false;
  std::optional<Velocity> teleop_;
  double teleop_wall_ = 0.0;
};

}  // namespace tb_dwa_assist
