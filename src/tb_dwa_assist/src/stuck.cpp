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

bool deepens(const Trajectory& traj, const ObstacleField& field, const Footprint& footprint) {
  const double floor = gapAt(traj.start, field, footprint) - field.resolution();
  for (const auto& p : traj.poses) {
    if (gapAt(p, field, footprint) < floor) return true;
  }
  return false;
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
  if (deepens(traj, field, footprint)) return std::nullopt;
  const double end_gap = traj.poses.empty() ? start_gap : gapAt(traj.poses.back(), field, footprint);
  if (end_gap <= start_gap + 1e-9) return std::nullopt;
  return back;
}

std::optional<Velocity> escapeCommand(const Pose2D& pose, const ObstacleField& field, const Footprint& footprint,
                                      double speed, double w, double duration, double dt) {
  const double start_gap = gapAt(pose, field, footprint);
  std::optional<Velocity> best;
  double best_gap = start_gap + 0.01;
  for (double v : {-speed, 0.0, speed}) {
    for (double turn : {-w, -0.5 * w, 0.0, 0.5 * w, w}) {
      if (v == 0.0 && turn == 0.0) continue;
      const Velocity vel{v, turn};
      const Trajectory traj = simulateArc(pose, vel, duration, dt);
      if (traj.poses.empty() || deepens(traj, field, footprint)) continue;
      const double end_gap = gapAt(traj.poses.back(), field, footprint);
      if (end_gap > best_gap) {
        best_gap = end_gap;
        best = vel;
      }
    }
  }
  return best;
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
