#include "tb_dwa_assist/dwa.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace tb_dwa_assist {

DwaPlanner::DwaPlanner(DwaConfig config) : config_(config) {
  auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("dwa: " + what);
  };
  require(config.v_samples >= 1 && config.w_samples >= 1, "v_samples and w_samples must be >= 1");
  require(config.clearance_cap > 0.0, "clearance_cap must be > 0, got " + std::to_string(config.clearance_cap));
  require(config.period > 0.0 && config.horizon > 0.0 && config.dt > 0.0, "period, horizon and dt must be > 0");
  require(config.planner.acc_v > 0.0 && config.robot.acc_v > 0.0, "acc_v must be > 0");
  require(config.footprint.radius > 0.0, "robot_radius must be > 0");
  require(config.robot.wheel_separation > 0.0 && config.planner.wheel_separation > 0.0, "wheel_separation must be > 0");
}

DwaResult DwaPlanner::plan(const Pose2D& pose, const Velocity& current, const Point& target,
                           const ObstacleField& field) const {
  const DwaConfig& c = config_;
  DwaResult result;
  const Window win = dynamicWindow(current, c.planner, c.robot, c.period);
  const double v_max = std::min(topSpeed(c.planner), topSpeed(c.robot));
  std::vector<ArcTurn> turns;  // one per turn rate of the window: the arcs' trigonometry, shared by their speeds
  turns.reserve(static_cast<size_t>(c.w_samples) + 1);
  auto turn = [&](double w) -> const ArcTurn& {
    for (const ArcTurn& t : turns)
      if (t.w() == w) return t;
    return turns.emplace_back(pose, w, c.horizon, c.dt);
  };
  for (const Velocity& vel : sampleWindow(win, c.v_samples, c.w_samples)) {
    if (!executable(vel, c.robot) || !executable(vel, c.planner)) continue;  // the firmware would bend the arc
    // Standing still is never a plan: it is where DWA's local minima leave a robot (the arbiter stops by itself
    // when the goal is reached).
    if (std::abs(vel.v) < 1e-3 && std::abs(vel.w) < c.min_turn) continue;
    Candidate cand;
    cand.vel = vel;
    const Trajectory traj = turn(vel.w).arc(vel.v);
    cand.gap = clearanceAlong(traj, field, c.footprint, c.clearance_cap);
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
  // Normalised, the clearance term would weigh as much a centimetre's difference in open space as at a wall: its
  // weight grows from 0 at clearance_cap to c3 where the robot touches its clearance.
  const double proximity = 1.0 - std::clamp(gapAt(pose, field, c.footprint), 0.0, c.clearance_cap) / c.clearance_cap;
  const double c3 = c.c3 * proximity;
  double best = -1e18;
  for (size_t i = 0; i < result.candidates.size(); ++i) {
    auto& cand = result.candidates[i];
    if (!cand.admissible) continue;
    cand.score = c.c1 * (c.c2 * norm(cand.heading, 0) + c3 * norm(cand.clearance, 1) + c.c4 * norm(cand.velocity, 2));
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
