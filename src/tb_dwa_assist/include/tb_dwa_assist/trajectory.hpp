// Arcs of constant (v, w): closed-form poses, as the robot would drive them.
#pragma once

#include <vector>

#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

Pose2D arcPose(const Pose2D& start, const Velocity& vel, double t);

struct Trajectory {
  Pose2D start;
  Velocity vel;
  std::vector<Pose2D> poses;    // poses[k] at time (k + 1) * dt
  std::vector<Point> headings;  // (cos, sin) of poses[k].yaw: the footprint's off-centre disc needs them per sample
  double dt = 0.1;
};

// What every arc of one turn rate w from one start shares, whatever its speed: at each sample the time, the chord's
// sinc factor and direction, and the heading. The DWA samples ~20 speeds per turn rate, and these are all the
// trigonometry an arc needs, so the planner works them out once per turn rate; arc(v) gives exactly arcPose's poses.
class ArcTurn {
 public:
  ArcTurn(const Pose2D& start, double w, double horizon, double dt);
  double w() const { return w_; }
  Trajectory arc(double v) const;

 private:
  struct Sample {
    double t, sinc;
    Point chord_dir;  // (cos, sin) of the mid-arc heading
    double yaw;
    Point heading;  // (cos, sin) of yaw
  };
  Pose2D start_;
  double w_, dt_;
  std::vector<Sample> samples_;
};

Trajectory simulateArc(const Pose2D& start, const Velocity& vel, double horizon, double dt);

}  // namespace tb_dwa_assist
