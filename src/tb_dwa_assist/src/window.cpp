#include "tb_dwa_assist/window.hpp"

#include <algorithm>
#include <cmath>

namespace tb_dwa_assist {

double topSpeed(const Limits& l) { return l.max_wheel > 0.0 ? std::min(l.max_v, l.max_wheel) : l.max_v; }

namespace {
double topTurn(const Limits& l) {
  return l.max_wheel > 0.0 ? std::min(l.max_w, l.max_wheel / (0.5 * l.wheel_separation)) : l.max_w;
}
}  // namespace

bool executable(const Velocity& vel, const Limits& l) {
  return l.max_wheel <= 0.0 || std::abs(vel.v) + std::abs(vel.w) * 0.5 * l.wheel_separation <= l.max_wheel + 1e-9;
}

Window dynamicWindow(const Velocity& current, const Limits& planner, const Limits& robot, double period) {
  const double v_min = std::max(planner.min_v, robot.min_v), v_max = std::min(topSpeed(planner), topSpeed(robot));
  const double w_max = std::min(topTurn(planner), topTurn(robot));
  const double acc_v = std::min(planner.acc_v, robot.acc_v), acc_w = std::min(planner.acc_w, robot.acc_w);
  // A current velocity outside the limits (the DQN turns at 1.5 rad/s, the planner allows 1.0) is clamped first,
  // so the window is never empty.
  const double v = std::clamp(current.v, v_min, v_max), w = std::clamp(current.w, -w_max, w_max);
  return {std::max(v_min, v - acc_v * period), std::min(v_max, v + acc_v * period),
          std::max(-w_max, w - acc_w * period), std::min(w_max, w + acc_w * period)};
}

std::vector<Velocity> sampleWindow(const Window& win, int n_v, int n_w) {
  std::vector<Velocity> out;
  out.reserve(static_cast<size_t>(n_v + 1) * (n_w + 1));
  auto lattice = [](double lo, double hi, int n, bool with_zero) {
    std::vector<double> values;
    for (int i = 0; i < n; ++i) values.push_back(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
    if (with_zero && lo <= 0.0 && hi >= 0.0 &&
        std::none_of(values.begin(), values.end(), [](double x) { return x == 0.0; })) {
      values.push_back(0.0);
    }
    return values;
  };
  for (double v : lattice(win.v_lo, win.v_hi, n_v, true)) {
    for (double w : lattice(win.w_lo, win.w_hi, n_w, true)) out.push_back({v, w});
  }
  return out;
}

}  // namespace tb_dwa_assist
