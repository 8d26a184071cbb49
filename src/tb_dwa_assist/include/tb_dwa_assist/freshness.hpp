// Whether the arbiter may act on its sensors: every scan, odometry and SLAM correction recent enough, in sim time
// and in wall time. The node measures the ages; this says which is too old and how to tell the user.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>
#include <string>

#include "tb_dwa_assist/params.hpp"

namespace tb_dwa_assist {

struct SensorAges {
  std::optional<double> scan, odom;         // s (sim time) since the latest message's stamp; nothing: none received
  double scan_wall = 0.0, odom_wall = 0.0;  // s (wall) since each arrived
  std::optional<double> map_odom_wall;      // s (wall) since tf map -> odom last arrived; nothing: never seen
  bool map_odom_static = false;             // map -> odom came on /tf_static: it never needs repeating
  std::optional<double> skew;               // s: ClockSkew's estimate (robot mode); nothing: not measured
  bool skew_pending = false;                // robot mode, too few scans for the estimate yet: not driven
};

// How far the sensor's stamps run from this computer's clock, measured from the messages themselves: the median age
// on arrival (now - stamp) over the last `window` scans, the skew plus a typical latency. Not the smallest: now()
// can lag as well (with a simulator's /clock under load), and one such scan would read as a skew. Positive: this
// clock is ahead (fresh data looks old, the robot never moves); negative: behind (old data looks fresh).
class ClockSkew {
 public:
  explicit ClockSkew(std::size_t window = 25, std::size_t needed = 5) : window_(window), needed_(needed) {}
  void add(double age);
  std::optional<double> estimate() const;  // nothing before `needed` scans
  void reset() { ages_.clear(); }

 private:
  std::size_t window_, needed_;
  std::deque<double> ages_;
};

// Above this the node warns that the clocks disagree (chrony); beyond the sensor timeout it refuses to drive.
constexpr double kSkewWarning = 0.1;

// Nothing when the sensors are usable, else why not (the text of ArbiterState.reason).
std::optional<std::string> staleReason(const SensorAges& ages, const ArbiterParams& params);

}  // namespace tb_dwa_assist
