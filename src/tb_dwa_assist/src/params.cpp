#include "tb_dwa_assist/params.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

namespace tb_dwa_assist {

namespace {

using RealRef = std::function<double&(ArbiterParams&)>;
using IntRef = std::function<int&(ArbiterParams&)>;

struct Real {
  RealRef ref;
  double lo;
  bool lo_open;  // value must be > lo (else >= lo)
  std::string what;
};
struct Integer {
  IntRef ref;
  int lo;
  std::string what;
};

const std::map<std::string, Real>& reals() {
  static const std::map<std::string, Real> table = [] {
    std::map<std::string, Real> t;
    auto positive = [&](const std::string& k, RealRef r) { t[k] = {std::move(r), 0.0, true, "a number > 0"}; };
    auto non_negative = [&](const std::string& k, RealRef r) { t[k] = {std::move(r), 0.0, false, "a number >= 0"}; };
    for (const std::string ns : {"planner", "robot"}) {
      auto limits = [ns](ArbiterParams& p) -> Limits& { return ns == "planner" ? p.dwa.planner : p.dwa.robot; };
      non_negative(ns + "/min_v", [limits](ArbiterParams& p) -> double& { return limits(p).min_v; });
      positive(ns + "/max_v", [limits](ArbiterParams& p) -> double& { return limits(p).max_v; });
      positive(ns + "/max_w", [limits](ArbiterParams& p) -> double& { return limits(p).max_w; });
      positive(ns + "/acc_v", [limits](ArbiterParams& p) -> double& { return limits(p).acc_v; });
      positive(ns + "/acc_w", [limits](ArbiterParams& p) -> double& { return limits(p).acc_w; });
      non_negative(ns + "/max_wheel", [limits](ArbiterParams& p) -> double& { return limits(p).max_wheel; });
      positive(ns + "/wheel_separation", [limits](ArbiterParams& p) -> double& { return limits(p).wheel_separation; });
    }
    positive("period", [](ArbiterParams& p) -> double& { return p.dwa.period; });
    positive("horizon", [](ArbiterParams& p) -> double& { return p.dwa.horizon; });
    positive("dt", [](ArbiterParams& p) -> double& { return p.dwa.dt; });
    non_negative("c1", [](ArbiterParams& p) -> double& { return p.dwa.c1; });
    non_negative("c2", [](ArbiterParams& p) -> double& { return p.dwa.c2; });
    non_negative("c3", [](ArbiterParams& p) -> double& { return p.dwa.c3; });
    non_negative("c4", [](ArbiterParams& p) -> double& { return p.dwa.c4; });
    positive("robot_radius", [](ArbiterParams& p) -> double& { return p.dwa.footprint.radius; });
    t["sensor_x"] = {[](ArbiterParams& p) -> double& { return p.dwa.footprint.sensor_x; }, -HUGE_VAL, false,
                     "a finite number (m)"};
    non_negative("sensor_clearance", [](ArbiterParams& p) -> double& { return p.dwa.footprint.sensor_radius; });
    non_negative("home_sensor_clearance", [](ArbiterParams& p) -> double& { return p.home_sensor_clearance; });
    positive("clearance_cap", [](ArbiterParams& p) -> double& { return p.dwa.clearance_cap; });
    non_negative("min_turn", [](ArbiterParams& p) -> double& { return p.dwa.min_turn; });
    // 0: the DWA never takes over (DQL alone; the arbiter still drives home)
    non_negative("takeover_distance", [](ArbiterParams& p) -> double& { return p.takeover_distance; });
    non_negative("takeover_lookahead", [](ArbiterParams& p) -> double& { return p.takeover_lookahead; });
    non_negative("release_margin", [](ArbiterParams& p) -> double& { return p.hand_back.margin; });
    non_negative("inflation", [](ArbiterParams& p) -> double& { return p.inflation; });
    positive("lookahead", [](ArbiterParams& p) -> double& { return p.lookahead; });
    non_negative("path_clearance", [](ArbiterParams& p) -> double& { return p.path_clearance; });
    positive("local_radius", [](ArbiterParams& p) -> double& { return p.local_radius; });
    positive("local_resolution", [](ArbiterParams& p) -> double& { return p.local_resolution; });
    positive("sensor_timeout", [](ArbiterParams& p) -> double& { return p.sensor_timeout; });
    positive("wall_timeout", [](ArbiterParams& p) -> double& { return p.wall_timeout; });
    positive("no_sensor_abort", [](ArbiterParams& p) -> double& { return p.no_sensor_abort; });
    positive("home_tolerance", [](ArbiterParams& p) -> double& { return p.home_tolerance; });
    positive("home_timeout", [](ArbiterParams& p) -> double& { return p.home_timeout; });
    positive("stuck_time", [](ArbiterParams& p) -> double& { return p.stuck_time; });
    positive("recovery_turn", [](ArbiterParams& p) -> double& { return p.recovery_turn; });
    non_negative("recovery_time", [](ArbiterParams& p) -> double& { return p.recovery_time; });
    non_negative("backup_speed", [](ArbiterParams& p) -> double& { return p.backup_speed; });
    positive("backup_check", [](ArbiterParams& p) -> double& { return p.backup_check; });
    non_negative("backup_margin", [](ArbiterParams& p) -> double& { return p.backup_margin; });
    non_negative("escape_gap", [](ArbiterParams& p) -> double& { return p.escape_gap; });
    non_negative("escape_speed", [](ArbiterParams& p) -> double& { return p.escape_speed; });
    non_negative("rotate_threshold", [](ArbiterParams& p) -> double& { return p.rotate_threshold; });
    positive("teleop_timeout", [](ArbiterParams& p) -> double& { return p.teleop_timeout; });
    return t;
  }();
  return table;
}

const std::map<std::string, Integer>& integers() {
  static const std::map<std::string, Integer> table = {
      {"v_samples", {[](ArbiterParams& p) -> int& { return p.dwa.v_samples; }, 1, "an integer >= 1"}},
      {"w_samples", {[](ArbiterParams& p) -> int& { return p.dwa.w_samples; }, 1, "an integer >= 1"}},
      {"release_scans", {[](ArbiterParams& p) -> int& { return p.hand_back.scans; }, 1, "an integer >= 1"}},
      {"max_assist_steps", {[](ArbiterParams& p) -> int& { return p.hand_back.max_steps; }, 0, "an integer >= 0"}},
      {"occupied_threshold",
       {[](ArbiterParams& p) -> int& { return p.occupied_threshold; }, 1, "an integer in [1, 100]"}},
  };
  return table;
}

const std::map<std::string, std::function<std::string&(ArbiterParams&)>>& strings() {
  static const std::map<std::string, std::function<std::string&(ArbiterParams&)>> table = {
      {"map_frame", [](ArbiterParams& p) -> std::string& { return p.map_frame; }},
      {"odom_frame", [](ArbiterParams& p) -> std::string& { return p.odom_frame; }},
      {"base_frame", [](ArbiterParams& p) -> std::string& { return p.base_frame; }},
  };
  return table;
}

[[noreturn]] void bad(const std::string& key, const std::string& expected, const ParamValue& got) {
  throw std::invalid_argument("parameter '" + key + "': expected " + expected + ", got " + describe(got));
}

}  // namespace

std::string describe(const ParamValue& value) {
  std::ostringstream out;
  std::visit(
      [&](const auto& v) {
        using V = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<V, bool>)
          out << (v ? "true" : "false");
        else if constexpr (std::is_same_v<V, std::string>)
          out << "'" << v << "'";
        else
          out << v;
      },
      value);
  return out.str();
}

void setParam(ArbiterParams& params, const std::string& key, const ParamValue& value) {
  if (const auto r = reals().find(key); r != reals().end()) {
    double x;
    if (const double* d = std::get_if<double>(&value))
      x = *d;
    else if (const int* i = std::get_if<int>(&value))
      x = *i;
    else
      bad(key, r->second.what, value);
    const Real& spec = r->second;
    if (!std::isfinite(x) || (spec.lo_open ? !(x > spec.lo) : !(x >= spec.lo))) bad(key, spec.what, value);
    spec.ref(params) = x;
    return;
  }
  if (const auto n = integers().find(key); n != integers().end()) {
    const int* i = std::get_if<int>(&value);
    if (!i || *i < n->second.lo || (key == "occupied_threshold" && *i > 100)) bad(key, n->second.what, value);
    n->second.ref(params) = *i;
    return;
  }
  if (const auto s = strings().find(key); s != strings().end()) {
    const std::string* str = std::get_if<std::string>(&value);
    if (!str || str->empty()) bad(key, "a frame name", value);
    s->second(params) = *str;
    return;
  }
  if (key == "unknown_cells") {
    const std::string* str = std::get_if<std::string>(&value);
    if (!str || (*str != "free" && *str != "occupied")) bad(key, "'free' or 'occupied'", value);
    params.unknown_cells = *str == "free" ? UnknownPolicy::kFree : UnknownPolicy::kOccupied;
    return;
  }
  if (key == "takeover_target") {
    const std::string* str = std::get_if<std::string>(&value);
    if (!str || (*str != "goal" && *str != "away")) bad(key, "'goal' or 'away'", value);
    params.takeover_to_goal = *str == "goal";
    return;
  }
  if (key == "sync_to_clock") {
    const bool* b = std::get_if<bool>(&value);
    if (!b) bad(key, "true or false", value);
    params.sync_to_clock = *b;
    return;
  }
  throw std::invalid_argument("unknown parameter '" + key + "' (known: see config/dwa.yaml)");
}

std::vector<std::string> paramNames() {
  std::vector<std::string> names{"unknown_cells", "sync_to_clock", "takeover_target"};
  for (const auto& [k, _] : reals()) names.push_back(k);
  for (const auto& [k, _] : integers()) names.push_back(k);
  for (const auto& [k, _] : strings()) names.push_back(k);
  std::sort(names.begin(), names.end());
  return names;
}

void validate(const ArbiterParams& p) {
  for (const auto* limits : {&p.dwa.planner, &p.dwa.robot}) {
    const std::string ns = limits == &p.dwa.planner ? "planner" : "robot";
    if (limits->min_v > limits->max_v)
      throw std::invalid_argument("parameter '" + ns + "/min_v' (" + std::to_string(limits->min_v) + ") exceeds '" +
                                  ns + "/max_v' (" + std::to_string(limits->max_v) + ")");
  }
  if (p.dwa.dt > p.dwa.horizon)
    throw std::invalid_argument("parameter 'dt' (" + std::to_string(p.dwa.dt) + ") exceeds 'horizon' (" +
                                std::to_string(p.dwa.horizon) + ")");
  DwaPlanner check(p.dwa);  // the planner's own checks (a window that can sample nothing, ...)
  static_cast<void>(Takeover(p.takeover_distance, p.hand_back));  // the hand-back rule's own checks
}

}  // namespace tb_dwa_assist
