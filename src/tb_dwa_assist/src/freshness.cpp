#include "tb_dwa_assist/freshness.hpp"

namespace tb_dwa_assist {

std::optional<std::string> staleReason(const SensorAges& ages, const ArbiterParams& p) {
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
  return std::nullopt;
}

}  // namespace tb_dwa_assist
