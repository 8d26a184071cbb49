#include "tb_dwa_assist/dwa.hpp"

#include <algorithm>
#include <cmath>

namespace tb_dwa_assist {

DwaResult DwaPlanner::plan(const Pose2D& pose, const Velocity& current, const Point& target,
                           const ObstacleField& field) const {
  const DwaConfig& c = config_;
  DwaResult result;
  const Window win = dynamicWindow(current, c.planner, c.robot, c.period);
  const double v_max = std::min(c.planner.max_v, c.robot.max_v);
  for (const Velocity& vel : sampleWindow(win, c.v_samples, c.w_samples)) {
    // Standing still is never a plan: it is where DWA's local minima leave a robot (the arbiter stops by itself
    // when the goal is reached).
    if (std::abs(vel.v) < 1e-3 && std::abs(vel.w) < c.min_turn) continue;
    Candidate cand;
    cand.vel = vel;
    const Trajectory traj = simulateArc(pose, vel, c.horizon, c.dt);
    cand.gap = clearanceAlong(traj, field, c.footprint);
    cand.admissible = admissible(vel, cand.gap, std::min(c.planner.acc_v, c.robot.acc_v), c.period);
    cand.heading = headingScore(traj, target);
    cand.clearance = clearanceScore(cand.gap, c.clearance_cap);
    cand.velocity = velocityScore(vel, v_max);
    result.candidates.push_back(cand);
  }
  // Fox et al. normalise each term over the window before weighting; a plain sum lets one term's range swamp others.
  double lo[3] = {1e9, 1e9, 1e9}, hi[3] = {-1e9, -1e9, -1e9};
  for (const auto& cand : result.candidates) {
    if (!cand.admissible) continue;
    const double terms[3] = {cand.heading, cand.clearance, cand.velocity};
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], terms[i]);
      hi[i] = std::max(hi[i], terms[i]);
    }
  }
  auto norm = [&](double x, int i) { return hi[i] - lo[i] > 1e-12 ? (x - lo[i]) / (hi[i] - lo[i]) : 0.0; };
  double best = -1e18;
  for (size_t i = 0; i < result.candidates.size(); ++i) {
    auto& cand = result.candidates[i];
    if (!cand.admissible) continue;
    cand.score = c.c1 * (c.c2 * norm(cand.heading, 0) + c.c3 * norm(cand.clearance, 1) + c.c4 * norm(cand.velocity, 2));
    if (cand.score > best) {
      best = cand.score;
      result.best = static_cast<int>(i);
    }
  }
  if (result.best >= 0) {
    result.found = true;
    result.cmd = result.candidates[result.best].vel;
  }
  return result;
}

}  // namespace tb_dwa_assist
