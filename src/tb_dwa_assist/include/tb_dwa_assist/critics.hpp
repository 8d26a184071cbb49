// The terms of G(v, w) = c1 (c2 heading + c3 dist + c4 velocity) (paper eq. 3, Fox et al. 1997), one piece each.
#pragma once

#include "tb_dwa_assist/geometry.hpp"
#include "tb_dwa_assist/obstacles.hpp"
#include "tb_dwa_assist/trajectory.hpp"

namespace tb_dwa_assist {

// 1 when the arc ends facing the target, 0 when facing away.
double headingScore(const Trajectory& traj, const Point& target);

// What must stay clear of obstacles: the robot's body disc, and optionally a second disc around the LiDAR (the DQN
// ends an episode when any scan range is below its collision distance, and the scanner sits off-centre).
struct Footprint {
  double radius = 0.105;
  double sensor_x = 0.0;       // sensor disc centre, forward of base_footprint (Burger: -0.032)
  double sensor_radius = 0.0;  // 0: no sensor disc
};

// Smallest gap between the footprint at `pose` and an obstacle (negative: overlap).
double gapAt(const Pose2D& pose, const ObstacleField& field, const Footprint& fp);

struct Clearance {
  double min_gap = 0.0;          // smallest gap between the robot disc and an obstacle along the arc (m)
  double distance_to_hit = 1e9;  // arc length driven before the first contact (m); 1e9 when none
};

Clearance clearanceAlong(const Trajectory& traj, const ObstacleField& field, const Footprint& footprint);

// Clearance capped at `cap` and scaled to [0, 1].
double clearanceScore(const Clearance& c, double cap);

// Forward speed scaled to [0, 1].
double velocityScore(const Velocity& vel, double max_v);

// Fox's admissibility: driving the arc for one control period and then braking stops before the first contact.
bool admissible(const Velocity& vel, const Clearance& c, double acc_v, double period);

}  // namespace tb_dwa_assist
