#include "tb_dwa_assist/ros_conversions.hpp"

#include <tb_msgs/ArbiterState.h>
#include <tb_msgs/DriveHomeAction.h>
#include <tf2/utils.h>

#include <cmath>
#include <stdexcept>

namespace tb_dwa_assist {

namespace {

void readParams(const XmlRpc::XmlRpcValue& value, const std::string& prefix, ArbiterParams& p) {
  for (auto it = value.begin(); it != value.end(); ++it) {
    const std::string key = prefix + it->first;
    XmlRpc::XmlRpcValue v = it->second;
    switch (v.getType()) {
      case XmlRpc::XmlRpcValue::TypeStruct:
        readParams(v, key + "/", p);
        break;
      case XmlRpc::XmlRpcValue::TypeBoolean:
        setParam(p, key, bool(v));
        break;
      case XmlRpc::XmlRpcValue::TypeInt:
        setParam(p, key, int(v));
        break;
      case XmlRpc::XmlRpcValue::TypeDouble:
        setParam(p, key, double(v));
        break;
      case XmlRpc::XmlRpcValue::TypeString:
        setParam(p, key, std::string(v));
        break;
      default:
        throw std::invalid_argument("parameter '" + key + "': expected a number, a boolean or a string, got " +
                                    v.toXml());
    }
  }
}

}  // namespace

ArbiterParams loadParams(const ros::NodeHandle& pnh) {
  ArbiterParams p;
  XmlRpc::XmlRpcValue all;
  if (pnh.getParam("", all) && all.getType() == XmlRpc::XmlRpcValue::TypeStruct) readParams(all, "", p);
  validate(p);
  return p;
}

Grid gridOf(const nav_msgs::OccupancyGrid& m, const ArbiterParams& p) {
  const auto& o = m.info.origin;
  if (std::abs(tf2::getYaw(o.orientation)) > 1e-6)
    throw std::invalid_argument("map: rotated origins are not supported");
  return Grid::fromOccupancy(static_cast<int>(m.info.width), static_cast<int>(m.info.height),
                             shortestDecimal(m.info.resolution), {o.position.x, o.position.y}, m.data,
                             p.occupied_threshold, p.unknown_cells);
}

ScanView scanView(const sensor_msgs::LaserScan& s) {
  ScanView v;
  v.ranges = s.ranges.data();
  v.count = s.ranges.size();
  v.angle_min = s.angle_min;
  v.angle_increment = s.angle_increment;
  v.range_min = s.range_min;
  v.range_max = s.range_max;
  return v;
}

Pose2D poseOf(const geometry_msgs::Transform& t) { return {t.translation.x, t.translation.y, tf2::getYaw(t.rotation)}; }

geometry_msgs::Pose2D pose2D(const Pose2D& p) {
  geometry_msgs::Pose2D out;
  out.x = p.x;
  out.y = p.y;
  out.theta = p.yaw;
  return out;
}

geometry_msgs::Twist twist(const Velocity& v) {
  geometry_msgs::Twist t;
  t.linear.x = v.v;
  t.angular.z = v.w;
  return t;
}

// The core's Controller lists ArbiterState's constants in their order.
static_assert(static_cast<int>(Controller::kDqn) == tb_msgs::ArbiterState::DQN &&
              static_cast<int>(Controller::kDwa) == tb_msgs::ArbiterState::DWA &&
              static_cast<int>(Controller::kRecovery) == tb_msgs::ArbiterState::RECOVERY &&
              static_cast<int>(Controller::kRotate) == tb_msgs::ArbiterState::ROTATE &&
              static_cast<int>(Controller::kDriveHome) == tb_msgs::ArbiterState::DRIVE_HOME &&
              static_cast<int>(Controller::kStop) == tb_msgs::ArbiterState::STOP &&
              static_cast<int>(Controller::kHeld) == tb_msgs::ArbiterState::HELD);

std::uint8_t controllerConstant(Controller c) { return static_cast<std::uint8_t>(c); }

diagnostic_msgs::DiagnosticStatus diagnosticStatus(const Decision& d, const Arbitration& core) {
  using S = diagnostic_msgs::DiagnosticStatus;
  const bool stop = d.controller == Controller::kStop, held = d.controller == Controller::kHeld;
  S status;
  status.level = stop ? S::ERROR : held ? S::WARN : S::OK;
  status.name = "dwa_arbiter: control";
  status.message = stop || held ? d.reason : controllerName(d.controller);
  auto value = [&](const std::string& key, const std::string& v) {
    diagnostic_msgs::KeyValue kv;
    kv.key = key, kv.value = v;
    status.values.push_back(kv);
  };
  value("controller", controllerName(d.controller));
  value("closest_obstacle", std::to_string(d.closest));
  value("takeovers", std::to_string(core.takeover().takeovers()));
  value("dwa_steps", std::to_string(core.dwaSteps()));
  value("dqn_steps", std::to_string(core.dqnSteps()));
  return status;
}

void fillState(tb_msgs::ArbiterState& state, const Decision& d, const Arbitration& core) {
  state.controller = controllerConstant(d.controller);
  state.reason = d.reason;
  state.closest_obstacle = d.closest;
  state.cmd = twist(d.cmd);
  state.takeovers = core.takeover().takeovers();
  state.dwa_steps = core.dwaSteps();
  state.dqn_steps = core.dqnSteps();
}

std::string outcomeConstant(DriveHomeOutcome o) {
  using R = tb_msgs::DriveHomeResult;
  switch (o) {
    case DriveHomeOutcome::kReached:
      return R::REACHED;
    case DriveHomeOutcome::kPreempted:
      return R::PREEMPTED;
    case DriveHomeOutcome::kTimeJump:
      return R::TIME_JUMP;
    case DriveHomeOutcome::kNoSensors:
      return R::NO_SENSORS;
    case DriveHomeOutcome::kTimeout:
      return R::TIMEOUT;
    case DriveHomeOutcome::kNoPath:
      return R::NO_PATH;
    case DriveHomeOutcome::kContinue:
      break;
  }
  return "";
}

tb_msgs::DriveHomeResult driveHomeResult(DriveHomeOutcome outcome, const DriveHome& home, const ros::Time& last_scan) {
  tb_msgs::DriveHomeResult result;
  result.success = outcome == DriveHomeOutcome::kReached;
  result.outcome = outcomeConstant(outcome);
  result.controller = home.controller();
  result.distance = home.status().remaining;
  if (home.start()) result.start = pose2D(*home.start());
  result.last_scan = last_scan;
  return result;
}

tb_msgs::DriveHomeFeedback driveHomeFeedback(const DriveHome& home) {
  tb_msgs::DriveHomeFeedback fb;
  fb.distance = home.status().remaining;
  fb.controller = home.controller();
  return fb;
}

tb_msgs::DwaCandidates candidatesMessage(const Pose2D& pose, const Point& target, const DwaResult& r, double horizon,
                                         const std_msgs::Header& header) {
  tb_msgs::DwaCandidates msg;
  msg.header = header;
  msg.start.x = pose.x;
  msg.start.y = pose.y;
  msg.start.theta = pose.yaw;
  msg.horizon = static_cast<float>(horizon);
  for (const auto& c : r.candidates) {
    msg.v.push_back(static_cast<float>(c.vel.v));
    msg.w.push_back(static_cast<float>(c.vel.w));
    msg.admissible.push_back(c.admissible);
    msg.heading.push_back(static_cast<float>(c.heading));
    msg.clearance.push_back(static_cast<float>(c.clearance));
    msg.velocity.push_back(static_cast<float>(c.velocity));
    msg.score.push_back(static_cast<float>(c.score));
  }
  msg.best = r.found ? r.best : -1;
  msg.target.x = target.x;
  msg.target.y = target.y;
  return msg;
}

}  // namespace tb_dwa_assist
