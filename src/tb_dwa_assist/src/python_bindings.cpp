// Python bindings of tb_dwa_core (module tb_dwa_assist._core): the arbiter's policy for in-process runs, the same
// code the dwa_arbiter node runs. Arrays of the wrong shape, non-finite poses and non-finite scan fields are a
// ValueError naming the argument, never a crash.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tb_dwa_assist/arbiter.hpp"
#include "tb_dwa_assist/arbitration.hpp"
#include "tb_dwa_assist/params.hpp"

namespace py = pybind11;
namespace tb = tb_dwa_assist;

namespace {

[[noreturn]] void bad(const std::string& what) { throw py::value_error(what); }

tb::Pose2D pose(const std::string& name, const std::tuple<double, double, double>& p) {
  const auto [x, y, yaw] = p;
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(yaw))
    bad(name + ": expected a finite (x, y, yaw), got (" + std::to_string(x) + ", " + std::to_string(y) + ", " +
        std::to_string(yaw) + ")");
  return {x, y, yaw};
}

tb::Point point(const std::string& name, const std::tuple<double, double>& p) {
  const auto [x, y] = p;
  if (!std::isfinite(x) || !std::isfinite(y))
    bad(name + ": expected a finite (x, y), got (" + std::to_string(x) + ", " + std::to_string(y) + ")");
  return {x, y};
}

void finite(const std::string& name, double v) {
  if (!std::isfinite(v)) bad(name + ": expected a finite number, got " + std::to_string(v));
}

// A scan's ranges as a 1-D float32 array (kept alive by the caller for the call) and its layout.
struct Scan {
  py::array_t<float, py::array::c_style | py::array::forcecast> ranges;
  tb::ScanView view;
};

Scan scan(const py::array& ranges, double angle_min, double angle_increment, double range_min, double range_max) {
  Scan s{py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(ranges), {}};
  if (!s.ranges || s.ranges.ndim() != 1 || s.ranges.shape(0) == 0)
    bad("ranges: expected a non-empty 1-D array of ranges, got shape " +
        std::string(py::str(py::getattr(ranges, "shape", py::none()))));
  finite("angle_min", angle_min);
  finite("angle_increment", angle_increment);
  finite("range_min", range_min);
  finite("range_max", range_max);
  if (angle_increment == 0.0) bad("angle_increment: expected a non-zero number, got 0");
  s.view.ranges = s.ranges.data();
  s.view.count = static_cast<std::size_t>(s.ranges.shape(0));
  s.view.angle_min = angle_min;
  s.view.angle_increment = angle_increment;
  s.view.range_min = range_min;
  s.view.range_max = range_max;
  return s;
}

tb::ParamValue paramValue(const std::string& key, const py::handle& v) {
  if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
  if (py::isinstance<py::int_>(v)) return v.cast<int>();
  if (py::isinstance<py::float_>(v)) return v.cast<double>();
  if (py::isinstance<py::str>(v)) return v.cast<std::string>();
  bad("parameter '" + key + "': expected a number, a boolean or a string, got " + std::string(py::repr(v)));
}

// {"planner": {"max_v": 0.55}, "c2": 2.0, ...} as config/dwa.yaml has it.
void setParams(tb::ArbiterParams& p, const py::dict& d, const std::string& prefix) {
  for (const auto& [k, v] : d) {
    const std::string key = prefix + py::str(k).cast<std::string>();
    if (py::isinstance<py::dict>(v))
      setParams(p, v.cast<py::dict>(), key + "/");
    else
      tb::setParam(p, key, paramValue(key, v));
  }
}

tb::Grid occupancyGrid(const py::array& data, double resolution, std::tuple<double, double> origin,
                       int occupied_threshold, const std::string& unknown) {
  auto grid = py::array_t<std::int8_t, py::array::c_style | py::array::forcecast>::ensure(data);
  if (!grid || grid.ndim() != 2) bad("data: expected a 2-D (height, width) array of occupancy values");
  if (unknown != "free" && unknown != "occupied") bad("unknown: expected 'free' or 'occupied', got '" + unknown + "'");
  const auto h = static_cast<int>(grid.shape(0)), w = static_cast<int>(grid.shape(1));
  std::vector<std::int8_t> cells(grid.data(), grid.data() + grid.size());
  return tb::Grid::fromOccupancy(w, h, resolution, point("origin", origin), cells, occupied_threshold,
                                 unknown == "free" ? tb::UnknownPolicy::kFree : tb::UnknownPolicy::kOccupied);
}

tb::Grid occupancyGrid(const py::array& data, double resolution, std::tuple<double, double> origin,
                       const tb::ArbiterParams& p) {
  return occupancyGrid(data, resolution, origin, p.occupied_threshold,
                       p.unknown_cells == tb::UnknownPolicy::kFree ? "free" : "occupied");
}

tb::Velocity velocity(const std::string& name, const std::tuple<double, double>& vel) {
  const auto [v, w] = vel;
  finite(name + ".v", v);
  finite(name + ".w", w);
  return {v, w};
}

// What the DWA side did, as a dict: {v, w, mode (plan | recovery | rotate), steered, no_path, arcs, best}.
// `arcs`: each scored arc as a tuple (some 800 of them: the in-process loop, which only drives, skips them).
void putAssist(py::dict& d, const tb::AssistCommand& out, bool arcs = true) {
  d["v"] = out.cmd.v;
  d["w"] = out.cmd.w;
  d["mode"] = tb::modeName(out.mode);
  d["steered"] = py::make_tuple(out.steered.x, out.steered.y);
  d["no_path"] = out.no_path;
  if (out.plan) {
    d["best"] = out.plan->found ? out.plan->best : -1;
    if (!arcs) return;
    py::list scored;
    for (const auto& a : out.plan->candidates)
      scored.append(py::make_tuple(a.vel.v, a.vel.w, a.admissible, a.heading, a.clearance, a.velocity, a.score));
    d["arcs"] = scored;
  }
}

// An Arbitration's carry-over state as a plain dict (a checkpoint's), and back; a missing key or a wrong type is a
// ValueError naming it.
constexpr const char* kStateKeys[] = {"in_charge", "takeover_steps", "clear_scans", "takeovers",
                                      "goal",      "dwa_steps",      "dqn_steps",   "replan_counter"};

py::dict stateDict(const tb::ArbitrationState& s) {
  py::dict d;
  d["in_charge"] = s.takeover.in_charge;
  d["takeover_steps"] = s.takeover.steps;
  d["clear_scans"] = s.takeover.clear;
  d["takeovers"] = s.takeover.takeovers;
  d["goal"] = s.goal ? py::object(py::make_tuple(s.goal->x, s.goal->y)) : py::object(py::none());
  d["dwa_steps"] = s.dwa_steps;
  d["dqn_steps"] = s.dqn_steps;
  d["replan_counter"] = s.replan_counter;
  return d;
}

tb::ArbitrationState stateOf(const py::dict& d) {
  for (const char* key : kStateKeys)
    if (!d.contains(key)) bad(std::string("arbiter state: missing '") + key + "'");
  auto count = [&](const char* key) {
    try {
      const long long v = d[key].cast<long long>();
      if (v < 0) bad(std::string("arbiter state: '") + key + "' must be >= 0, got " + std::to_string(v));
      return v;
    } catch (const py::cast_error&) {
      bad(std::string("arbiter state: '") + key + "' must be an integer");
    }
  };
  tb::ArbitrationState s;
  s.takeover.in_charge = py::bool_(d["in_charge"]);
  s.takeover.steps = static_cast<int>(count("takeover_steps"));
  s.takeover.clear = static_cast<int>(count("clear_scans"));
  s.takeover.takeovers = static_cast<std::uint32_t>(count("takeovers"));
  if (!d["goal"].is_none()) {
    try {
      s.goal = point("arbiter state: 'goal'", d["goal"].cast<std::tuple<double, double>>());
    } catch (const py::cast_error&) {
      bad("arbiter state: 'goal' must be None or (x, y)");
    }
  }
  s.dwa_steps = static_cast<std::uint32_t>(count("dwa_steps"));
  s.dqn_steps = static_cast<std::uint32_t>(count("dqn_steps"));
  s.replan_counter = static_cast<int>(count("replan_counter"));
  return s;
}

// A decision as a dict: {controller, reason, v, w, closest}, and the DWA side's keys when it ran.
py::dict decisionDict(const tb::Decision& decision, bool arcs) {
  py::dict d;
  if (decision.assist) putAssist(d, *decision.assist, arcs);
  d["controller"] = tb::controllerName(decision.controller);
  d["reason"] = decision.reason;
  d["v"] = decision.cmd.v;
  d["w"] = decision.cmd.w;
  d["closest"] = decision.closest;
  return d;
}

// The arbiter's inputs; `s` must outlive the returned view.
tb::ArbiterInput arbiterInput(const Scan& s, std::optional<std::tuple<double, double, double>> robot,
                              std::tuple<double, double> current, double now, std::optional<std::string> stale) {
  tb::ArbiterInput in;
  in.scan = s.view;
  if (robot) in.pose = pose("pose", *robot);
  in.current = velocity("current", current);
  finite("now", now);
  in.now = now;
  in.stale = std::move(stale);
  return in;
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "tb_dwa_core: the DWA arbiter's policy (takeover, assist controller, drive-home outcomes)";
  // std::invalid_argument (bad parameters, grids) becomes ValueError.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const std::invalid_argument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });

  py::class_<tb::ArbiterParams>(m, "ArbiterParams")
      .def(py::init<>())
      .def_static(
          "from_dict",
          [](const py::dict& d) {
            tb::ArbiterParams p;
            setParams(p, d, "");
            tb::validate(p);
            return p;
          },
          py::arg("params"), "From config/dwa.yaml's mapping; unknown keys and bad values are a ValueError.")
      .def_readonly("takeover_distance", &tb::ArbiterParams::takeover_distance)
      .def_readonly("takeover_lookahead", &tb::ArbiterParams::takeover_lookahead)
      .def_property_readonly("release_margin", [](const tb::ArbiterParams& p) { return p.hand_back.margin; })
      .def_property_readonly("release_scans", [](const tb::ArbiterParams& p) { return p.hand_back.scans; })
      .def_property_readonly("takeover_target",
                             [](const tb::ArbiterParams& p) { return p.takeover_to_goal ? "goal" : "away"; })
      .def_property_readonly("max_assist_steps", [](const tb::ArbiterParams& p) { return p.hand_back.max_steps; })
      .def_readonly("home_tolerance", &tb::ArbiterParams::home_tolerance)
      .def_readonly("home_timeout", &tb::ArbiterParams::home_timeout)
      .def_readonly("no_sensor_abort", &tb::ArbiterParams::no_sensor_abort)
      .def_readonly("occupied_threshold", &tb::ArbiterParams::occupied_threshold)
      .def_property_readonly(
          "unknown_cells",
          [](const tb::ArbiterParams& p) { return p.unknown_cells == tb::UnknownPolicy::kFree ? "free" : "occupied"; })
      .def_property_readonly("period", [](const tb::ArbiterParams& p) { return p.dwa.period; });
  m.def("param_names", &tb::paramNames);

  m.def(
      "closest_return",
      [](const py::array& ranges, double range_min, double range_max) {
        const Scan s = scan(ranges, 0.0, 1.0, range_min, range_max);
        return tb::closestReturn(s.view);
      },
      py::arg("ranges"), py::arg("range_min"), py::arg("range_max"));

  py::class_<tb::Takeover>(m, "Takeover")
      .def(py::init([](double distance) { return tb::Takeover(distance, tb::ArbiterParams{}.hand_back); }),
           py::arg("distance"), "The paper's takeover distance, ArbiterParams' default hand-back rule.")
      .def_static(
          "from_params", [](const tb::ArbiterParams& p) { return tb::Takeover(p.takeover_distance, p.hand_back); },
          py::arg("params"), "takeover_distance and the hand-back rule (release_margin, ...) of `params`.")
      .def(
          "update",
          [](tb::Takeover& t, double closest) {
            finite("closest", closest);
            const auto d = t.update(closest);
            return std::make_tuple(d.dwa, d.new_takeover);
          },
          py::arg("closest"), "(the DWA drives this step, a new takeover)")
      .def("reset", &tb::Takeover::reset)
      .def_property_readonly("takeovers", &tb::Takeover::takeovers)
      .def_property_readonly("dwa_in_charge", &tb::Takeover::dwaInCharge)
      .def_property_readonly("distance", &tb::Takeover::distance)
      .def_property_readonly("release_distance",
                             [](const tb::Takeover& t) { return t.distance() + t.handBack().margin; });

  py::class_<tb::AssistController>(m, "AssistController")
      .def(py::init<const tb::ArbiterParams&>(), py::arg("params"))
      .def(
          "set_map",
          [](tb::AssistController& c, const py::array& data, double resolution, std::tuple<double, double> origin,
             int occupied_threshold, const std::string& unknown) {
            c.setMap(occupancyGrid(data, resolution, origin, occupied_threshold, unknown));
          },
          py::arg("data"), py::arg("resolution"), py::arg("origin"), py::arg("occupied_threshold") = 65,
          py::arg("unknown") = "free", "An OccupancyGrid's cells (-1/0..100), row 0 at the origin's y.")
      .def_property_readonly("has_map", &tb::AssistController::hasMap)
      .def(
          "reachable",
          [](const tb::AssistController& c, std::tuple<double, double> from, std::tuple<double, double> to) {
            return c.reachable(point("start", from), point("goal", to));
          },
          py::arg("start"), py::arg("goal"))
      .def("reset_path", &tb::AssistController::resetPath)
      .def("restart_progress", &tb::AssistController::restartProgress)
      .def("reset", &tb::AssistController::reset)
      .def(
          "command",
          [](tb::AssistController& c, std::tuple<double, double, double> robot, std::tuple<double, double> current,
             const py::array& ranges, double angle_min, double angle_increment, double range_min, double range_max,
             double now, std::tuple<double, double> target, bool has_goal, bool drive_home) {
            const Scan s = scan(ranges, angle_min, angle_increment, range_min, range_max);
            tb::AssistInput in;
            in.pose = pose("pose", robot);
            in.current = velocity("current", current);
            in.scan = s.view;
            finite("now", now);
            in.now = now;
            in.target = point("target", target);
            in.has_goal = has_goal;
            in.drive_home = drive_home;
            py::dict d;
            putAssist(d, c.command(in));
            return d;
          },
          py::arg("pose"), py::arg("current"), py::arg("ranges"), py::arg("angle_min"), py::arg("angle_increment"),
          py::arg("range_min"), py::arg("range_max"), py::arg("now"), py::arg("target"), py::arg("has_goal") = true,
          py::arg("drive_home") = false,
          "The DWA side's command: {v, w, mode (plan | recovery | rotate), steered, no_path, arcs, best}.");

  py::class_<tb::DriveHome>(m, "DriveHome")
      .def(py::init([](std::tuple<double, double> target, const tb::ArbiterParams& params, double tolerance,
                       double timeout) {
             return tb::DriveHome(point("target", target), tb::driveHomeLimits(tolerance, timeout, params));
           }),
           py::arg("target"), py::arg("params"), py::arg("tolerance") = 0.0, py::arg("timeout") = 0.0,
           "One drive home to `target` (map frame); tolerance and timeout 0: the parameters' (home_tolerance, "
           "home_timeout).")
      .def(
          "judge",
          [](tb::DriveHome& h, std::tuple<double, double, double> robot, double elapsed,
             const tb::AssistController& assist, bool fresh, double elapsed_wall) {
            tb::DriveHomeStep step;
            step.pose = pose("pose", robot);
            step.fresh = fresh;
            finite("elapsed", elapsed);
            finite("elapsed_wall", elapsed_wall);
            step.elapsed = elapsed;
            step.elapsed_wall = elapsed_wall;
            return std::string(tb::outcomeName(h.judge(step, assist)));
          },
          py::arg("pose"), py::arg("elapsed"), py::arg("assist"), py::arg("fresh") = true,
          py::arg("elapsed_wall") = 0.0,
          "'' while the drive goes on, else its outcome (reached, timeout, no_sensors, no_path, ...), as the node's "
          "drive_home action judges each step; `elapsed` in s of sim time since the goal arrived.")
      .def_property_readonly("remaining", [](const tb::DriveHome& h) { return h.status().remaining; })
      .def_property_readonly(
          "start",
          [](const tb::DriveHome& h) -> std::optional<std::tuple<double, double, double>> {
            if (!h.start()) return std::nullopt;
            return std::make_tuple(h.start()->x, h.start()->y, h.start()->yaw);
          },
          "The first pose known since the goal arrived (None before), as the result reports it.")
      .def_property_readonly(
          "controller", [](const tb::DriveHome& h) { return h.controller(); },
          "What drove the last command ('none' before any), as the result reports it.")
      .def(
          "failure_text",
          [](const tb::DriveHome& h, const std::string& outcome) {
            for (auto o :
                 {tb::DriveHomeOutcome::kReached, tb::DriveHomeOutcome::kPreempted, tb::DriveHomeOutcome::kTimeJump,
                  tb::DriveHomeOutcome::kNoSensors, tb::DriveHomeOutcome::kTimeout, tb::DriveHomeOutcome::kNoPath})
              if (outcome == tb::outcomeName(o)) return h.failureText(o);
            throw py::value_error(
                "outcome: expected one of reached, preempted, time_jump, no_sensors, timeout, "
                "no_path, got '" +
                outcome + "'");
          },
          py::arg("outcome"), "The arbiter's log line for a drive home that ended with `outcome`.");

  py::class_<tb::Arbitration>(m, "Arbitration")
      .def(py::init<const tb::ArbiterParams&>(), py::arg("params"),
           "The dwa_arbiter node's decisions: who drives each DQN command, and each step of a drive home.")
      .def(
          "set_map",
          [](tb::Arbitration& a, const py::array& data, double resolution, std::tuple<double, double> origin) {
            a.setMap(occupancyGrid(data, resolution, origin, a.params()));
          },
          py::arg("data"), py::arg("resolution"), py::arg("origin"),
          "An OccupancyGrid's cells (-1/0..100), row 0 at the origin's y; occupied and unknown as the parameters say.")
      .def(
          "set_goal", [](tb::Arbitration& a, std::tuple<double, double> goal) { a.setGoal(point("goal", goal)); },
          py::arg("goal"), "The episode's goal, map frame (as /goal).")
      .def("restart", &tb::Arbitration::restart)
      .def(
          "state", [](const tb::Arbitration& a) { return stateDict(a.state()); },
          "What carries over from one episode into the next (takeover rule, goal, counters, replanning cadence): "
          "taken between an episode's end and its drive home, it is all the state there is.")
      .def(
          "restore", [](tb::Arbitration& a, const py::dict& state) { a.restore(stateOf(state)); }, py::arg("state"),
          "Set a fresh Arbitration to a state() (a checkpoint's); ValueError naming a missing or bad key.")
      .def(
          "decide",
          [](tb::Arbitration& a, std::optional<std::tuple<double, double, double>> robot,
             std::tuple<double, double> current, const py::array& ranges, double angle_min, double angle_increment,
             double range_min, double range_max, double now, std::tuple<double, double> dqn,
             std::optional<std::string> stale, bool arcs) {
            const Scan s = scan(ranges, angle_min, angle_increment, range_min, range_max);
            const auto [v, w] = dqn;  // a non-finite command is the arbiter's to refuse
            return decisionDict(a.decide(arbiterInput(s, robot, current, now, std::move(stale)), {v, w}), arcs);
          },
          py::arg("pose"), py::arg("current"), py::arg("ranges"), py::arg("angle_min"), py::arg("angle_increment"),
          py::arg("range_min"), py::arg("range_max"), py::arg("now"), py::arg("dqn"), py::arg("stale") = py::none(),
          py::arg("arcs") = false,
          "The command for the DQN's (v, w): {controller (dqn | dwa | recovery | rotate | stop), reason, v, w, "
          "closest, ...}; `stale`: why the sensors cannot be used (a stop); `arcs`: each scored arc too, as "
          "(v, w, admissible, heading, clearance, velocity, score) under 'arcs'.")
      .def(
          "start_drive_home",
          [](tb::Arbitration& a, std::tuple<double, double> target, double tolerance, double timeout) {
            return a.startDriveHome(point("target", target), tolerance, timeout);
          },
          py::arg("target"), py::arg("tolerance") = 0.0, py::arg("timeout") = 0.0,
          "A DriveHome to `target`; the controller forgets the episode. Tolerance and timeout 0: the parameters'.")
      .def(
          "drive_home_step",
          [](tb::Arbitration& a, tb::DriveHome& home, std::optional<std::tuple<double, double, double>> robot,
             std::tuple<double, double> current, const py::array& ranges, double angle_min, double angle_increment,
             double range_min, double range_max, double now, double elapsed, std::optional<std::string> stale,
             double elapsed_wall, bool arcs) {
            const Scan s = scan(ranges, angle_min, angle_increment, range_min, range_max);
            const tb::ArbiterInput in = arbiterInput(s, robot, current, now, std::move(stale));
            finite("elapsed", elapsed);
            finite("elapsed_wall", elapsed_wall);
            tb::DriveHomeStep step;
            step.pose = in.pose;
            step.fresh = !in.stale && in.pose;
            step.elapsed = elapsed;
            step.elapsed_wall = elapsed_wall;
            const tb::DriveHomeDecision d = a.driveHomeStep(home, step, in);
            return std::make_tuple(std::string(tb::outcomeName(d.outcome)), decisionDict(d.decision, arcs));
          },
          py::arg("home"), py::arg("pose"), py::arg("current"), py::arg("ranges"), py::arg("angle_min"),
          py::arg("angle_increment"), py::arg("range_min"), py::arg("range_max"), py::arg("now"), py::arg("elapsed"),
          py::arg("stale") = py::none(), py::arg("elapsed_wall") = 0.0, py::arg("arcs") = false,
          "(outcome, decision): outcome '' while the drive goes on, else reached, timeout, no_path, ...; the "
          "decision's command is a stop once it ends. `elapsed`: s of sim time since the goal arrived; `arcs` as "
          "decide's.")
      .def_property_readonly("takeovers", [](const tb::Arbitration& a) { return a.takeover().takeovers(); })
      .def_property_readonly("dwa_in_charge", [](const tb::Arbitration& a) { return a.takeover().dwaInCharge(); })
      .def_property_readonly("dwa_steps", &tb::Arbitration::dwaSteps)
      .def_property_readonly("dqn_steps", &tb::Arbitration::dqnSteps)
      .def_property_readonly("has_map", [](const tb::Arbitration& a) { return a.assist().hasMap(); })
      .def_property_readonly("goal", [](const tb::Arbitration& a) -> std::optional<std::tuple<double, double>> {
        if (!a.goal()) return std::nullopt;
        return std::make_tuple(a.goal()->x, a.goal()->y);
      });
}
