#include "tb_dwa_assist/critics.hpp"

#include <algorithm>
#include <cmath>

namespace tb_dwa_assist {

double headingScore(const Trajectory& traj, const Point& target) {
  const Pose2D& end = traj.poses.empty() ? traj.start : traj.poses.back();
  const double error = wrapAngle(std::atan2(target.y - end.y, target.x - end.x) - end.yaw);
  return 1.0 - std::abs(error) / M_PI;
}

double gapAt(const Pose2D& p, const ObstacleField& field, const Footprint& fp) {
  double gap = field.distance({p.x, p.y}) - fp.radius;
  if (fp.sensor_radius > 0.0) {
    const Point sensor{p.x + fp.sensor_x * std::cos(p.yaw), p.y + fp.sensor_x * std::sin(p.yaw)};
    gap = std::min(gap, field.distance(sensor) - fp.sensor_radius);
  }
  return gap;
}

Clearance clearanceAlong(const Trajectory& traj, const ObstacleField& field, const Footprint& footprint) {
  Clearance c;
  const double start_gap = gapAt(traj.start, field, footprint);
  c.min_gap = start_gap;
  double travelled = 0.0, end_gap = start_gap;
  Point prev{traj.start.x, traj.start.y};
  for (const auto& p : traj.poses) {
    const double before = travelled;
    travelled += distance(prev, {p.x, p.y});
    prev = {p.x, p.y};
    const double gap = gapAt(p, field, footprint);
    c.min_gap = std::min(c.min_gap, gap);
    end_gap = gap;
    // Free at the start: the first sample in contact. Touching already: any sample deeper than the start.
    const bool contact = start_gap > 0.0 ? gap < 0.0 : gap < start_gap - 1e-9;
    if (contact && c.distance_to_hit >= 1e9) c.distance_to_hit = before;  // only the distance up to the last free one
  }
  // Touching, a translating arc must set off away from the obstacle and end farther out than it started (the
  // field is quantised and reads 0 inside obstacles, so it cannot see a millimetre deeper). Rotations are judged by
  // the samples alone: they keep the body disc in place but swing the sensor disc.
  if (start_gap <= 0.0 && std::abs(traj.vel.v) > 1e-9) {
    const Point away = field.awayFrom({traj.start.x, traj.start.y});
    const double sign = traj.vel.v > 0 ? 1.0 : -1.0;
    const double outward = sign * (std::cos(traj.start.yaw) * away.x + std::sin(traj.start.yaw) * away.y);
    if (outward < 0.2 || end_gap <= start_gap + 1e-9) c.distance_to_hit = 0.0;
  }
  return c;
}

double clearanceScore(const Clearance& c, double cap) { return std::clamp(c.min_gap, 0.0, cap) / cap; }

double velocityScore(const Velocity& vel, double max_v) {
  return max_v > 0 ? std::clamp(vel.v / max_v, 0.0, 1.0) : 0.0;
}

bool admissible(const Velocity& vel, const Clearance& c, double acc_v, double period) {
  if (c.distance_to_hit >= 1e9) return true;
  // The command runs for a whole period before the next one can brake: Fox's v <= sqrt(2 a dist) plus that period.
  const double v = std::abs(vel.v);
  return v * period + v * v / (2.0 * acc_v) < c.distance_to_hit;
}

}  // namespace tb_dwa_assist
