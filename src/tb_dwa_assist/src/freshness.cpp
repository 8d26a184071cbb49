#include "tb_dwa_assist/freshness.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace tb_dwa_assist {

void ClockSkew::add(double age) {
  ages_.push_back(age);
  if (ages_.size() > window_) ages_.pop_front();
}

std::optional<double> ClockSkew::estimate() const {
  if (ages_.size() < needed_) return std::nullopt;
  std::vector<double> sorted(ages_.begin(), ages_.end());
  const auto mid = sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2);
  std::nth_element(sorted.begin(), mid, sorted.end());
  return *mid;
}

std::optional<std::string> staleReason(const SensorAges& ages, const ArbiterParams& p) {
  // First: with the clocks this far apart every age below is wrong.
  if (ages.skew && std::abs(*ages.skew) > p.sensor_timeout) {
    char text[200];
    std::snprintf(text, sizeof text, "clock skew: this computer's clock is %.2f s %s the /scan stamps",
                  std::abs(*ages.skew), *ages.skew > 0 ? "ahead of" : "behind");
    return std::string(text) + " (sensor_timeout " + std::to_string(p.sensor_timeout) +
           " s): synchronise the robot's and this computer's clocks (chrony; check with chronyc tracking)";
  }
  if (!ages.scan || *ages.scan > p.sensor_timeout)
    return "no /scan younger than " + std::to_string(p.sensor_timeout) + " s";
  if (!ages.odom || *ages.odom > p.sensor_timeout)
    return "no /odom younger than " + std::to_string(p.sensor_timeout) + " s";
  // With a simulator's clock, sim time stops when the simulator dies and every stamp stays "young": ask the wall
  // clock too. In lockstep nothing arrives between commands; there the wait for the answering scan decides.
  if (!p.sync_to_clock && (ages.scan_wall > p.wall_timeout || ages.odom_wall > p.wall_timeout))
    return "no /scan and /odom received for " + std::to_string(p.wall_timeout) + " s (wall)";
  if (ages.map_odom_wall && !ages.map_odom_static && *ages.map_odom_wall > p.wall_timeout)
    return "no tf " + p.map_frame + " -> " + p.odom_frame + " for " + std::to_string(p.wall_timeout) +
           " s (wall): is SLAM running?";
  // Until then a clock far behind would make old data look fresh.
  if (ages.skew_pending) return "measuring the clock skew to the /scan stamps (the first scans)";
  return std::nullopt;
}

}  // namespace tb_dwa_assist
