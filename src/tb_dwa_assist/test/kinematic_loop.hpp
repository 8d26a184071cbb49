// A small closed loop for the planner tests: the true world as segments and circles, a 360-beam LDS-01 scan of it
// from the Burger's LiDAR with Gaussian range noise drawn from a fixed seed, and unicycle steps of one control
// period (the simulator's model; it stops the robot at contact, which the tests assert never comes).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "maze.hpp"
#include "tb_dwa_assist/arbiter.hpp"
#include "tb_dwa_assist/trajectory.hpp"

namespace tb_dwa_assist::test {

struct Segment {
  Point a, b;
};
struct Circle {
  Point centre;
  double radius;
};
struct World {
  std::vector<Segment> segments;
  std::vector<Circle> circles;
};

inline void addBox(World& w, const Box& b) {
  const double x0 = b.cx - b.sx / 2, x1 = b.cx + b.sx / 2, y0 = b.cy - b.sy / 2, y1 = b.cy + b.sy / 2;
  w.segments.push_back({{x0, y0}, {x1, y0}});
  w.segments.push_back({{x1, y0}, {x1, y1}});
  w.segments.push_back({{x1, y1}, {x0, y1}});
  w.segments.push_back({{x0, y1}, {x0, y0}});
}

// maze_physical as the simulator sees it: the boxes of maze.hpp, the parked robot as its circle.
inline World mazeWorld() {
  World w;
  const auto& boxes = mazeBoxes();
  for (std::size_t i = 0; i + 1 < boxes.size(); ++i) addBox(w, boxes[i]);
  w.circles.push_back({{1.6, 1.75}, 0.105});
  return w;
}

// A straight wall along x = `x`.
inline World wallWorld(double x) {
  World w;
  w.segments.push_back({{x, -5.0}, {x, 5.0}});
  return w;
}

inline double distanceTo(const World& w, Point p) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : w.segments) {
    const double dx = s.b.x - s.a.x, dy = s.b.y - s.a.y;
    const double t = std::clamp(((p.x - s.a.x) * dx + (p.y - s.a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - s.a.x - t * dx, p.y - s.a.y - t * dy));
  }
  for (const auto& c : w.circles) best = std::min(best, distance(p, c.centre) - c.radius);
  return best;
}

// Range along the ray from `o` at `angle` to the first surface, infinity when there is none.
inline double raycast(const World& w, Point o, double angle) {
  const double ux = std::cos(angle), uy = std::sin(angle);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& s : w.segments) {
    const double ex = s.b.x - s.a.x, ey = s.b.y - s.a.y;
    const double den = ux * ey - uy * ex;
    if (std::abs(den) < 1e-12) continue;
    const double qx = s.a.x - o.x, qy = s.a.y - o.y;
    const double t = (qx * ey - qy * ex) / den, u = (qx * uy - qy * ux) / den;
    if (t > 0.0 && u >= 0.0 && u <= 1.0) best = std::min(best, t);
  }
  for (const auto& c : w.circles) {
    const double qx = o.x - c.centre.x, qy = o.y - c.centre.y;
    const double b = qx * ux + qy * uy, disc = b * b - (qx * qx + qy * qy - c.radius * c.radius);
    if (disc < 0.0) continue;
    const double t = -b - std::sqrt(disc);
    if (t > 0.0) best = std::min(best, t);
  }
  return best;
}

constexpr double kLidarX = -0.032;  // the Burger's base_scan, forward of base_footprint
constexpr double kBodyRadius = 0.105;
constexpr double kCollisionRange = 0.13;  // the DQN's collision test on the closest scan range

class KinematicLoop {
 public:
  KinematicLoop(World world, Pose2D start, double sigma, unsigned seed)
      : world_(std::move(world)), pose_(start), sigma_(sigma), rng_(seed) {
    rescan();
  }

  const Pose2D& pose() const { return pose_; }
  const Velocity& current() const { return current_; }
  double now() const { return now_; }

  // The scan at the current pose (hls_lfcd_lds_driver's layout; a return below range_min reads as no return).
  ScanView scan() const { return lds01View(ranges_); }

  // True geometry: distance from the LiDAR, and from the body disc's edge, to the closest surface.
  double lidarDistance() const { return distanceTo(world_, lidar()); }
  double bodyGap() const { return distanceTo(world_, {pose_.x, pose_.y}) - kBodyRadius; }

  // Drive `cmd` for `period`, then scan.
  void step(const Velocity& cmd, double period = 0.2) {
    pose_ = arcPose(pose_, cmd, period);
    current_ = cmd;
    now_ += period;
    rescan();
  }

 private:
  Point lidar() const { return {pose_.x + kLidarX * std::cos(pose_.yaw), pose_.y + kLidarX * std::sin(pose_.yaw)}; }

  void rescan() {
    ranges_.assign(360, std::numeric_limits<float>::infinity());
    const Point o = lidar();
    for (int i = 0; i < 360; ++i) {
      double r = raycast(world_, o, pose_.yaw + i * 2 * M_PI / 360);
      if (!std::isfinite(r) || r > 3.5) continue;
      if (sigma_ > 0.0) r += sigma_ * noise_(rng_);
      if (r >= 0.12 && r <= 3.5) ranges_[static_cast<std::size_t>(i)] = static_cast<float>(r);
    }
  }

  World world_;
  Pose2D pose_;
  Velocity current_;
  double now_ = 0.2;
  std::normal_distribution<double> noise_{0.0, 1.0};
  double sigma_;
  std::mt19937 rng_;
  std::vector<float> ranges_;
};

}  // namespace tb_dwa_assist::test
