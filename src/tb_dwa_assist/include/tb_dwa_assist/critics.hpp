// The terms of G(v, w) = c1 (c2 heading + c3 dist + c4 velocity) (paper eq. 3, Fox et al. 1997), one piece each.
#pragma once

#include "tb_dwa_assist/geometry.hpp"
#include "tb_dwa_assist/obstacles.hpp"
#include "tb_dwa_assist/trajectory.hpp"

namespace tb_dwa_assist {

// 1 when the arc ends facing the target, 0 when facing away.
double headingScore(const Trajectory& traj, const Point& target);

struct Clearance {
  double min_gap = 0.0;            // smallest gap between the robot disc and an obstacle along the arc (m)
  double distance_to_hit = 1e9;    // arc length driven before the first contact (m); 1e9 when none
};

Clearance clearanceAlong(const Trajectory& traj, const ObstacleField& field, double robot_radius);

// Clearance capped at `cap` and scaled to [0, 1].
double clearanceScore(const Clearance& c, double cap);

// Forward speed scaled to [0, 1].
double velocityScore(const Velocity& vel, double max_v);

// Fox's admissibility: driving the arc for one control period and then braking stops before the first contact.
bool admissible(const Velocity& vel, const Clearance& c, double acc_v, double period);

}  // namespace tb_dwa_assist
