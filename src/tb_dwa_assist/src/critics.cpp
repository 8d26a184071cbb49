#include "tb_dwa_assist/critics.hpp"

#include <algorithm>
#include <cmath>

namespace tb_dwa_assist {

double headingScore(const Trajectory& traj, const Point& target) {
  const Pose2D& end = traj.poses.empty() ? traj.start : traj.poses.back();
  const double error = wrapAngle(std::atan2(target.y - end.y, target.x - end.x) - end.yaw);
  return 1.0 - std::abs(error) / M_PI;
}

Clearance clearanceAlong(const Trajectory& traj, const ObstacleField& field, double robot_radius) {
  Clearance c;
  const double start_gap = field.distance({traj.start.x, traj.start.y}) - robot_radius;
  c.min_gap = start_gap;
  // Touching already (gap <= 0): only getting deeper counts as a contact, so the robot can leave.
  const double contact_below = std::min(0.0, start_gap) - 1e-9;
  double travelled = 0.0;
  Point prev{traj.start.x, traj.start.y};
  for (const auto& p : traj.poses) {
    const double before = travelled;
    travelled += distance(prev, {p.x, p.y});
    prev = {p.x, p.y};
    const double gap = field.distance({p.x, p.y}) - robot_radius;
    c.min_gap = std::min(c.min_gap, gap);
    if (gap < contact_below && c.distance_to_hit >= 1e9) {
      // The contact lies somewhere after the last free sample: count only the distance up to that sample.
      c.distance_to_hit = before;
    }
  }
  return c;
}

double clearanceScore(const Clearance& c, double cap) { return std::clamp(c.min_gap, 0.0, cap) / cap; }

double velocityScore(const Velocity& vel, double max_v) { return max_v > 0 ? std::clamp(vel.v / max_v, 0.0, 1.0) : 0.0; }

bool admissible(const Velocity& vel, const Clearance& c, double acc_v, double period) {
  if (c.distance_to_hit >= 1e9) return true;
  // The command runs for a whole period before the next one can brake: Fox's v <= sqrt(2 a dist) plus that period.
  const double v = std::abs(vel.v);
  return v * period + v * v / (2.0 * acc_v) < c.distance_to_hit;
}

}  // namespace tb_dwa_assist
