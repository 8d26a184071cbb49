// Plain 2D types shared by the planner pieces (REP 103: metres, radians, counter-clockwise).
#pragma once

#include <cmath>

namespace tb_dwa_assist {

struct Point {
  double x = 0.0;
  double y = 0.0;
};

struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
};

struct Velocity {
  double v = 0.0;  // m/s, forward
  double w = 0.0;  // rad/s, counter-clockwise
};

inline double wrapAngle(double a) {
  a = std::fmod(a + M_PI, 2.0 * M_PI);
  if (a < 0) a += 2.0 * M_PI;
  return a - M_PI;
}

// `child`, given relative to `parent`, in the frame `parent` is given in (map -> odom composed with odom -> base).
inline Pose2D compose(const Pose2D& parent, const Pose2D& child) {
  return {parent.x + std::cos(parent.yaw) * child.x - std::sin(parent.yaw) * child.y,
          parent.y + std::sin(parent.yaw) * child.x + std::cos(parent.yaw) * child.y,
          wrapAngle(parent.yaw + child.yaw)};
}

inline double distance(const Point& a, const Point& b) { return std::hypot(a.x - b.x, a.y - b.y); }

}  // namespace tb_dwa_assist
