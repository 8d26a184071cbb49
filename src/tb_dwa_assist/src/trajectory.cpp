#include "tb_dwa_assist/trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace tb_dwa_assist {

namespace {
double sincOf(double half) { return std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half; }
}  // namespace

Pose2D arcPose(const Pose2D& s, const Velocity& vel, double t) {
  // Chord length times the mid-arc direction: exact for any w, including w -> 0.
  const double half = 0.5 * vel.w * t;
  const double chord = vel.v * t * sincOf(half);
  return {s.x + chord * std::cos(s.yaw + half), s.y + chord * std::sin(s.yaw + half), wrapAngle(s.yaw + vel.w * t)};
}

ArcTurn::ArcTurn(const Pose2D& start, double w, double horizon, double dt) : start_(start), w_(w), dt_(dt) {
  const int n = static_cast<int>(std::ceil(horizon / dt - 1e-9));
  samples_.reserve(n);
  for (int k = 1; k <= n; ++k) {
    const double t = std::min(k * dt, horizon);
    const double half = 0.5 * w * t;
    const double yaw = wrapAngle(start.yaw + w * t);
    samples_.push_back({t,
                        sincOf(half),
                        {std::cos(start.yaw + half), std::sin(start.yaw + half)},
                        yaw,
                        {std::cos(yaw), std::sin(yaw)}});
  }
}

Trajectory ArcTurn::arc(double v) const {
  Trajectory traj;
  traj.start = start_;
  traj.vel = {v, w_};
  traj.dt = dt_;
  traj.poses.reserve(samples_.size());
  traj.headings.reserve(samples_.size());
  for (const Sample& s : samples_) {
    const double chord = v * s.t * s.sinc;  // arcPose's operations, in its order
    traj.poses.push_back({start_.x + chord * s.chord_dir.x, start_.y + chord * s.chord_dir.y, s.yaw});
    traj.headings.push_back(s.heading);
  }
  return traj;
}

Trajectory simulateArc(const Pose2D& start, const Velocity& vel, double horizon, double dt) {
  return ArcTurn(start, vel.w, horizon, dt).arc(vel.v);
}

}  // namespace tb_dwa_assist
