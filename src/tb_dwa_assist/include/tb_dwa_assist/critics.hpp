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
  double min_gap = 0.0;          // smallest gap between the footprint and an obstacle along the arc, start included (m)
  double mean_gap = 0.0;         // mean gap over the arc's samples after the start, each capped (what is scored)
  double distance_to_hit = 1e9;  // arc length driven before the first contact (m); 1e9 when none
};

// Contact: a sample inside the clearance (gap < 0). Within one field cell of it already (the field is quantised to
// a cell), a sample more than a cell deeper than the start, or an arc whose footprint sets off toward the obstacle,
// so that an arc which keeps or widens the gap (sliding along a wall, turning away) stays admissible there.
// `cap` caps each sample's gap in mean_gap.
Clearance clearanceAlong(const Trajectory& traj, const ObstacleField& field, const Footprint& footprint,
                         double cap = 1e9);

// The mean gap mapped from [-cap, cap] to [0, 1]: 0.5 on the clearance's edge, more for arcs that move away from
// obstacles, less for arcs that stay inside the clearance (a robot there must still prefer the way out).
double clearanceScore(const Clearance& c, double cap);

// Cosine between the direction in which `vel` sets off the centre of the footprint's binding disc (the one with the
// smaller gap: the LiDAR disc moves sideways when the robot turns in place) and the direction away from the closest
// obstacle there: 1 straight away, -1 straight toward it, 0 along it (or where the field is flat).
double outwardCosine(const Pose2D& pose, const Velocity& vel, const ObstacleField& field, const Footprint& footprint);

// Forward speed scaled to [0, 1].
double velocityScore(const Velocity& vel, double max_v);

// Fox's admissibility: driving the arc for one control period and then braking stops before the first contact.
bool admissible(const Velocity& vel, const Clearance& c, double acc_v, double period);

}  // namespace tb_dwa_assist
