// No progress toward the target for a while: the planner is in a local minimum and should recover.
#pragma once

#include <optional>

#include "tb_dwa_assist/critics.hpp"
#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

class StuckDetector {
 public:
  StuckDetector(double window_s = 3.0, double min_progress_m = 0.05)
      : window_(window_s), min_progress_(min_progress_m) {}

  // Feed the distance to the target at time t (s); true once it has not improved by min_progress for window_s.
  bool update(double t, double distance_to_target);
  void reset() { started_ = false; }

 private:
  double window_, min_progress_;
  bool started_ = false;
  double best_ = 0.0, since_ = 0.0;
};

// Inside the clearance already (the gap is at most `below`; 0: the footprint or the LiDAR disc touches), facing
// the obstacle: reverse straight at `speed` when `duration` of that sets off away from the obstacle, never goes
// deeper and ends farther out. Nothing when the robot is clear, or reversing would not free it (the obstacle
// beside or behind: the planner's arcs along or away from it are the way out then).
std::optional<Velocity> backUpCommand(const Pose2D& pose, const ObstacleField& field, const Footprint& footprint,
                                      double speed, double duration, double dt, double below = 0.0);

// Stuck close to an obstacle, where every forward arc toward the target grazes it and turning in place swings the
// LiDAR back in: of reversing, turning in place and creeping forward, each straight or turning either way at `w`,
// the command whose arc over `duration` ends farthest out, never reading deeper than the start on the way; nothing
// when none ends at least a centimetre farther out.
std::optional<Velocity> escapeCommand(const Pose2D& pose, const ObstacleField& field, const Footprint& footprint,
                                      double speed, double w, double duration, double dt);

// Whether the trajectory reads the gap more than a field cell below its start's anywhere on the way.
bool deepens(const Trajectory& traj, const ObstacleField& field, const Footprint& footprint);

// Turn in place toward the freest direction (largest scan range), at `w` rad/s.
Velocity recoveryCommand(const double* ranges, int n, double angle_min, double angle_increment, double w);

}  // namespace tb_dwa_assist
