#include "tb_dwa_assist/trajectory.hpp"

#include <cmath>

namespace tb_dwa_assist {

Pose2D arcPose(const Pose2D& s, const Velocity& vel, double t) {
  // Chord length times the mid-arc direction: exact for any w, including w -> 0.
  const double half = 0.5 * vel.w * t;
  const double sinc = std::abs(half) < 1e-6 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = vel.v * t * sinc;
  return {s.x + chord * std::cos(s.yaw + half), s.y + chord * std::sin(s.yaw + half), wrapAngle(s.yaw + vel.w * t)};
}

Trajectory simulateArc(const Pose2D& start, const Velocity& vel, double horizon, double dt) {
  Trajectory traj;
  traj.start = start;
  traj.vel = vel;
  traj.dt = dt;
  const int n = static_cast<int>(std::ceil(horizon / dt - 1e-9));
  traj.poses.reserve(n);
  for (int k = 1; k <= n; ++k) traj.poses.push_back(arcPose(start, vel, std::min(k * dt, horizon)));
  return traj;
}

}  // namespace tb_dwa_assist
