// Arcs of constant (v, w): closed-form poses, as the robot would drive them.
#pragma once

#include <vector>

#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

Pose2D arcPose(const Pose2D& start, const Velocity& vel, double t);

struct Trajectory {
  Pose2D start;
  Velocity vel;
  std::vector<Pose2D> poses;  // poses[k] at time (k + 1) * dt
  double dt = 0.1;
};

Trajectory simulateArc(const Pose2D& start, const Velocity& vel, double horizon, double dt);

}  // namespace tb_dwa_assist
