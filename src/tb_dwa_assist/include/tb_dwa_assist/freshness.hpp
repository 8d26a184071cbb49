// Whether the arbiter may act on its sensors: every scan, odometry and SLAM correction recent enough, in sim time
// and in wall time. The node measures the ages; this says which is too old and how to tell the user.
#pragma once

#include <optional>
#include <string>

#include "tb_dwa_assist/params.hpp"

namespace tb_dwa_assist {

struct SensorAges {
  std::optional<double> scan, odom;         // s (sim time) since the latest message's stamp; nothing: none received
  double scan_wall = 0.0, odom_wall = 0.0;  // s (wall) since each arrived
  std::optional<double> map_odom_wall;      // s (wall) since tf map -> odom last arrived; nothing: never seen
  bool map_odom_static = false;             // map -> odom came on /tf_static: it never needs repeating
};

// Nothing when the sensors are usable, else why not (the text of ArbiterState.reason).
std::optional<std::string> staleReason(const SensorAges& ages, const ArbiterParams& params);

}  // namespace tb_dwa_assist
