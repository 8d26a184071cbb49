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
};

// How far the sensor's stamps run from this computer's clock, measured from the messages themselves: the smallest
// age on arrival (now - stamp) over the last `window` scans. Transport only adds to an age, so the smallest is the
// skew plus the shortest latency. Positive: this clock is ahead (fresh data looks old, the robot never moves);
// negative: behind (old data looks fresh). A positive age could be latency, so it takes `needed` scans; a negative
// one is this clock behind by at least that much, from the first scan.
class ClockSkew {
 public:
  explicit ClockSkew(std::size_t window = 25, std::size_t needed = 5) : window_(window), needed_(needed) {}
  void add(double age);
  std::optional<double> estimate() const;  // nothing before `needed` scans, unless one arrived "before" its stamp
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
