// The dynamic window: velocities reachable within one control period under the acceleration limits.
#pragma once

#include <vector>

#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

struct Limits {
  double min_v = 0.0;  // paper Table 2
  double max_v = 0.55;
  double max_w = 1.0;  // |w| <= max_w (Table 2: min -1.00, max 1.00)
  double acc_v = 2.5;
  double acc_w = 3.2;
  // Each wheel's speed, as the OpenCR firmware clamps it (0: no per-wheel limit). The firmware clamps each wheel on
  // its own, which bends the arc: a sample beyond it is an arc the robot does not drive.
  double max_wheel = 0.0;          // m/s
  double wheel_separation = 0.16;  // m
};

// The fastest straight-line speed within `limits` (max_v, or the wheels' limit if lower).
double topSpeed(const Limits& limits);
// Whether the robot drives (v, w) as commanded: |v| + |w| separation / 2 within each wheel's limit.
bool executable(const Velocity& vel, const Limits& limits);

struct Window {
  double v_lo, v_hi, w_lo, w_hi;
};

// `robot` caps what the hardware can execute (Burger: 0.22 m/s, 2.84 rad/s, 0.21 m/s per wheel): samples never
// exceed it (the wheels' limit also needs executable() per sample).
Window dynamicWindow(const Velocity& current, const Limits& planner, const Limits& robot, double period);

// n_v x n_w samples on a regular lattice including the window's corners; v = 0 is always included when reachable.
std::vector<Velocity> sampleWindow(const Window& window, int n_v, int n_w);

}  // namespace tb_dwa_assist
