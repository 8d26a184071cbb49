#include "tb_dwa_assist/critics.hpp"

#include <algorithm>
#include <cmath>

namespace tb_dwa_assist {

namespace {

// Footprint discs closer to their obstacles than this (cosine) set off toward them (about 6 degrees: the field's
// central differences on noisy scan points tilt a wall's normal by a few degrees).
constexpr double kTowardCosine = -0.1;

struct Disc {
  double offset;  // centre, forward of base_footprint
  double gap;
};

// `heading`: (cos, sin) of p.yaw, when the caller has them.
Disc bindingDisc(const Pose2D& p, const Point* heading, const ObstacleField& field, const Footprint& fp) {
  Disc d{0.0, field.distance({p.x, p.y}) - fp.radius};
  if (fp.sensor_radius > 0.0) {
    const double c = heading ? heading->x : std::cos(p.yaw), s = heading ? heading->y : std::sin(p.yaw);
    const Point sensor{p.x + fp.sensor_x * c, p.y + fp.sensor_x * s};
    const double gap = field.distance(sensor) - fp.sensor_radius;
    if (gap < d.gap) d = {fp.sensor_x, gap};
  }
  return d;
}

Disc bindingDisc(const Pose2D& p, const ObstacleField& field, const Footprint& fp) {
  return bindingDisc(p, nullptr, field, fp);
}

}  // namespace

double headingScore(const Trajectory& traj, const Point& target) {
  const Pose2D& end = traj.poses.empty() ? traj.start : traj.poses.back();
  const double error = wrapAngle(std::atan2(target.y - end.y, target.x - end.x) - end.yaw);
  return 1.0 - std::abs(error) / M_PI;
}

double gapAt(const Pose2D& p, const ObstacleField& field, const Footprint& fp) { return bindingDisc(p, field, fp).gap; }

double outwardCosine(const Pose2D& p, const Velocity& vel, const ObstacleField& field, const Footprint& fp) {
  const double offset = bindingDisc(p, field, fp).offset;
  const double c = std::cos(p.yaw), s = std::sin(p.yaw);
  const Point centre{p.x + offset * c, p.y + offset * s};
  // A point `offset` ahead of the wheel axle moves with v along the heading plus w * offset across it.
  const Point rate{vel.v * c - vel.w * offset * s, vel.v * s + vel.w * offset * c};
  const Point away = field.awayFrom(centre);
  const double speed = std::hypot(rate.x, rate.y);
  return speed > 1e-12 ? (rate.x * away.x + rate.y * away.y) / speed : 0.0;
}

Clearance clearanceAlong(const Trajectory& traj, const ObstacleField& field, const Footprint& footprint, double cap) {
  Clearance c;
  const double start_gap = gapAt(traj.start, field, footprint);
  // Within a cell of the clearance the field cannot tell a few millimetres: a sample may read up to a cell
  // deeper than the start without counting as contact, so an arc along a wall is not refused for the grid's
  // steps; an arc that sets off toward the obstacle is refused instead.
  const double cell = field.resolution();
  const bool near = start_gap < cell;
  const double floor = near ? std::min(0.0, start_gap - cell) : 0.0;
  if (near && outwardCosine(traj.start, traj.vel, field, footprint) < kTowardCosine) c.distance_to_hit = 0.0;
  c.min_gap = start_gap;
  double sum = 0.0;
  const bool headings = traj.headings.size() == traj.poses.size();
  size_t hit = traj.poses.size();
  for (size_t k = 0; k < traj.poses.size(); ++k) {
    const Pose2D& p = traj.poses[k];
    const double gap = bindingDisc(p, headings ? &traj.headings[k] : nullptr, field, footprint).gap;
    c.min_gap = std::min(c.min_gap, gap);
    sum += std::min(gap, cap);
    if (gap < floor && hit == traj.poses.size()) hit = k;
  }
  if (c.distance_to_hit >= 1e9 && hit < traj.poses.size()) {
    // The arc length up to the last free sample, only for an arc that hits (most do not).
    double travelled = 0.0;
    Point prev{traj.start.x, traj.start.y};
    for (size_t k = 0; k < hit; ++k) {
      travelled += distance(prev, {traj.poses[k].x, traj.poses[k].y});
      prev = {traj.poses[k].x, traj.poses[k].y};
    }
    c.distance_to_hit = travelled;
  }
  // The start is where the robot is whatever it does: only the samples ahead tell arcs apart.
  c.mean_gap = traj.poses.empty() ? std::min(start_gap, cap) : sum / double(traj.poses.size());
  return c;
}

double clearanceScore(const Clearance& c, double cap) { return 0.5 + 0.5 * std::clamp(c.mean_gap, -cap, cap) / cap; }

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
