// The Dynamic Window Approach planner: sample the window, simulate arcs, drop inadmissible ones, maximise G.
#pragma once

#include <vector>

#include "tb_dwa_assist/critics.hpp"
#include "tb_dwa_assist/obstacles.hpp"
#include "tb_dwa_assist/window.hpp"

namespace tb_dwa_assist {

struct DwaConfig {
  Limits planner;                                          // paper Table 2
  Limits robot{0.0, 0.22, 2.84, 2.5, 3.2, 0.2097, 0.160};  // TurtleBot3 Burger (wheels: OpenCR firmware)
  double period = 0.2;                                     // control period (s): one DQN step
  double horizon = 1.7;                                    // arc simulation time (s)
  double dt = 0.1;                                         // arc sampling step (s)
  int v_samples = 20;
  int w_samples = 40;
  double c1 = 1.0, c2 = 2.0, c3 = 0.2, c4 = 0.2;  // eq. 3 weights; c2..c4 are Fox et al.'s alpha, beta, gamma
  Footprint footprint;                            // body disc (+ optional sensor disc)
  double clearance_cap = 0.3;                     // gaps above this score the same (m)
  double min_turn = 0.2;                          // |w| below this at v = 0 counts as standing still (rad/s)
};

struct Candidate {
  Velocity vel;
  double heading = 0, clearance = 0, velocity = 0, score = 0;
  bool admissible = false;
  Clearance gap;
};

struct DwaResult {
  bool found = false;  // false: no admissible arc (the caller stops or recovers)
  Velocity cmd;        // best admissible command
  std::vector<Candidate> candidates;
  int best = -1;
};

class DwaPlanner {
 public:
  // Throws std::invalid_argument for a configuration that cannot score anything (no samples, cap <= 0, ...).
  explicit DwaPlanner(DwaConfig config);
  const DwaConfig& config() const { return config_; }

  DwaResult plan(const Pose2D& pose, const Velocity& current, const Point& target, const ObstacleField& field) const;

 private:
  DwaConfig config_;
};

}  // namespace tb_dwa_assist
