#include "tb_dwa_assist/stuck.hpp"

#include <cmath>

namespace tb_dwa_assist {

bool StuckDetector::update(double t, double d) {
  if (!started_ || d < best_ - min_progress_) {
    started_ = true;
    best_ = d;
    since_ = t;
    return false;
  }
  return t - since_ >= window_;
}

std::optional<Velocity> backUpCommand(const Pose2D& pose, const ObstacleField& field, const Footprint& footprint,
                                      double speed, double duration, double dt, double below) {
  const double start_gap = gapAt(pose, field, footprint);
  if (speed <= 0.0 || start_gap > below) return std::nullopt;
  const Velocity back{-speed, 0.0};
  // Straight back must lead out: set off away from the obstacle (not along it, where turning away is the way out),
  // never read a cell deeper than the start, and end farther out.
  if (outwardCosine(pose, back, field, footprint) < 0.2) return std::nullopt;
  const Trajectory traj = simulateArc(pose, back, duration, dt);
  double end_gap = start_gap;
  for (const auto& p : traj.poses) {
    end_gap = gapAt(p, field, footprint);
    if (end_gap < start_gap - field.resolution()) return std::nullopt;
  }
  if (end_gap <= start_gap + 1e-9) return std::nullopt;
  return back;
}

Velocity recoveryCommand(const double* ranges, int n, double angle_min, double angle_increment, double w) {
  int best = -1;
  double best_range = -1.0;
  for (int i = 0; i < n; ++i) {
    const double r = std::isfinite(ranges[i]) && ranges[i] > 0.0 ? ranges[i] : 1e9;  // no return: free
    if (r > best_range) {
      best_range = r;
      best = i;
    }
  }
  if (best < 0) return {0.0, w};
  const double angle = wrapAngle(angle_min + best * angle_increment);
  return {0.0, angle >= 0.0 ? std::abs(w) : -std::abs(w)};
}

}  // namespace tb_dwa_assist
