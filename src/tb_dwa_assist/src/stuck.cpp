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
                                      double speed, double duration, double dt) {
  if (speed <= 0.0 || gapAt(pose, field, footprint) > 0.0) return std::nullopt;
  const Velocity back{-speed, 0.0};
  const Clearance c = clearanceAlong(simulateArc(pose, back, duration, dt), field, footprint);
  if (c.distance_to_hit < 1e9) return std::nullopt;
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
