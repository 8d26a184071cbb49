// What the arbiter has heard and when: the latest scan's and odometry's stamps and arrival times, map -> odom's
// arrivals and the clock skew, from which SensorAges (freshness.hpp) are measured. The node keeps the messages
// themselves; this keeps the times, so the rules on them are tested without ROS. Times: stamps and now in ns of
// the ROS clock, wall in s.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tb_dwa_assist/freshness.hpp"
#include "tb_dwa_assist/stamps.hpp"

namespace tb_dwa_assist {

class SensorLog {
 public:
  // `measure_skew`: on a robot the stamps come from its own clock (not in lockstep). A skew beyond
  // `sensor_timeout` is not warned about: the arbiter stops on it, saying so (staleReason).
  SensorLog(bool measure_skew, double sensor_timeout) : measure_skew_(measure_skew), sensor_timeout_(sensor_timeout) {}

  struct ScanArrival {
    StampOrder order = StampOrder::kNew;  // kLate: ignored; kClockBack: the log started over from this scan
    bool drop_odom = false;               // kClockBack: the odometry kept is from the old clock
    std::optional<std::string> warning;   // the clocks disagree: say so (at once, then every 30 s of wall time)
  };
  // A scan stamped `stamp` arrived when the clock read `now` (0: no /clock yet, no age to measure).
  ScanArrival scan(std::int64_t stamp, std::int64_t now, double wall);
  void odom(std::int64_t stamp, double wall);
  void mapToOdom(bool is_static, double wall);

  std::optional<std::int64_t> scanStamp() const { return scan_; }
  // The odometry of the latest scan's instant has come (in lockstep it is published just before the scan).
  bool odomOfScan() const { return scan_ && odom_ && *odom_ >= *scan_; }
  SensorAges ages(std::int64_t now, double wall) const;
  // Why the sensors cannot be used at `now` (0: no /clock yet); nothing when they can.
  std::optional<std::string> stale(std::int64_t now, double wall, const ArbiterParams& params) const;

 private:
  bool measure_skew_;
  double sensor_timeout_;
  std::optional<std::int64_t> scan_, odom_;
  double scan_wall_ = 0.0, odom_wall_ = 0.0;
  std::optional<double> map_odom_wall_;
  bool map_odom_static_ = false;
  ClockSkew skew_;
  std::optional<double> skew_warned_;  // wall time of the last warning
};

// Whether a status report is due: on each change, else once per `period` s (wall).
class ChangeGate {
 public:
  explicit ChangeGate(double period = 1.0) : period_(period) {}
  bool due(int level, const std::string& message, double wall);

 private:
  double period_;
  std::optional<double> last_wall_;
  int level_ = -1;
  std::string message_;
};

}  // namespace tb_dwa_assist
