#include "tb_dwa_assist/sensor_log.hpp"

#include <cmath>
#include <cstdio>

namespace tb_dwa_assist {

SensorLog::ScanArrival SensorLog::scan(std::int64_t stamp, std::int64_t now, double wall) {
  ScanArrival out;
  out.order = stampOrder(stamp, scan_, now);
  if (out.order == StampOrder::kLate) return out;
  if (out.order == StampOrder::kClockBack) {
    // A restarted simulator starts its clock again: what was learnt about the old timeline means nothing now.
    out.drop_odom = odom_ && *odom_ > stamp;
    if (out.drop_odom) odom_.reset();
    skew_.reset();
  }
  scan_ = stamp;
  scan_wall_ = wall;
  if (!measure_skew_ || now == 0) return out;
  skew_.add(double(now - stamp) * 1e-9);
  const std::optional<double> skew = skew_.estimate();
  if (!skew || std::abs(*skew) <= kSkewWarning || std::abs(*skew) > sensor_timeout_) return out;
  if (skew_warned_ && wall - *skew_warned_ < 30.0) return out;
  skew_warned_ = wall;
  char text[200];
  std::snprintf(text, sizeof text,
                "this computer's clock is %.2f s %s the /scan stamps: synchronise the clocks (chrony; chronyc "
                "tracking)",
                std::abs(*skew), *skew > 0 ? "ahead of" : "behind");
  out.warning = text;
  return out;
}

void SensorLog::odom(std::int64_t stamp, double wall) {
  odom_ = stamp;
  odom_wall_ = wall;
}

void SensorLog::mapToOdom(bool is_static, double wall) {
  map_odom_static_ = map_odom_static_ || is_static;
  map_odom_wall_ = wall;
}

SensorAges SensorLog::ages(std::int64_t now, double wall) const {
  SensorAges a;
  if (scan_) a.scan = double(now - *scan_) * 1e-9, a.scan_wall = wall - scan_wall_;
  if (odom_) a.odom = double(now - *odom_) * 1e-9, a.odom_wall = wall - odom_wall_;
  if (map_odom_wall_) a.map_odom_wall = wall - *map_odom_wall_;
  a.map_odom_static = map_odom_static_;
  if (measure_skew_) a.skew = skew_.estimate(), a.skew_pending = !a.skew;
  return a;
}

std::optional<std::string> SensorLog::stale(std::int64_t now, double wall, const ArbiterParams& params) const {
  // With use_sim_time, now() is 0 until the first /clock: every stamp would look young.
  if (now == 0) return std::string("no /clock yet (use_sim_time is set)");
  return staleReason(ages(now, wall), params);
}

bool ChangeGate::due(int level, const std::string& message, double wall) {
  if (last_wall_ && level == level_ && message == message_ && wall - *last_wall_ < period_) return false;
  last_wall_ = wall, level_ = level, message_ = message;
  return true;
}

}  // namespace tb_dwa_assist
