#include "tb_dwa_assist/arbitration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tb_dwa_assist {

Controller controllerOf(AssistMode mode) {
  switch (mode) {
    case AssistMode::kRecovery:
      return Controller::kRecovery;
    case AssistMode::kRotate:
      return Controller::kRotate;
    case AssistMode::kPlan:
      break;
  }
  return Controller::kDwa;
}

const char* controllerName(Controller controller) {
  switch (controller) {
    case Controller::kDqn:
      return "dqn";
    case Controller::kDwa:
      return "dwa";
    case Controller::kRecovery:
      return "recovery";
    case Controller::kRotate:
      return "rotate";
    case Controller::kDriveHome:
      return "drive_home";
    case Controller::kStop:
      return "stop";
    case Controller::kHeld:
      return "held";
  }
  return "?";
}

Arbitration::Arbitration(const ArbiterParams& params)
    : params_(params), takeover_(params.takeover_distance, params.hand_back), assist_(params) {}

void Arbitration::setGoal(Point goal) {
  goal_ = goal;
  assist_.resetPath();
}

ArbitrationState Arbitration::state() const {
  return {takeover_.state(), goal_, dwa_steps_, dqn_steps_, assist_.replanCounter()};
}

void Arbitration::restore(const ArbitrationState& state) {
  if (state.replan_counter < 0) throw std::invalid_argument("arbitration state: replan_counter must be >= 0");
  takeover_.restore(state.takeover);
  goal_ = state.goal;
  dwa_steps_ = state.dwa_steps;
  dqn_steps_ = state.dqn_steps;
  assist_.restoreReplanCounter(state.replan_counter);
  assist_.reset();
}

void Arbitration::restart() {
  assist_.reset();
  takeover_.reset();
}

AssistCommand Arbitration::assistCommand(const ArbiterInput& in, Point target, bool has_goal, bool drive_home) {
  return assist_.command({*in.pose, in.current, in.scan, in.now, target, has_goal, drive_home});
}

namespace {
Decision held(const Hold& hold, double closest) {
  return {Controller::kHeld, hold.reason, hold.cmd, closest, std::nullopt};
}
}  // namespace

Decision Arbitration::decide(const ArbiterInput& in, Velocity dqn) {
  Decision d;
  d.closest = closestReturn(in.scan);
  if (in.hold) return held(*in.hold, d.closest);
  if (!std::isfinite(dqn.v) || !std::isfinite(dqn.w)) {
    d.reason = "non-finite DQN command";
    return d;
  }
  if (in.stale || !in.pose) {
    d.reason = in.stale ? *in.stale : "no robot pose";
    return d;
  }
  // The rule sees the closest return now, or where the DQN's command is taking the robot (takeover_lookahead).
  const double predicted = params_.takeover_lookahead > 0.0 && params_.takeover_distance > 0.0
                               ? closestAfter(in.scan, dqn, params_.takeover_lookahead, params_.dwa.footprint.sensor_x)
                               : d.closest;
  const double judged = std::min(d.closest, predicted);
  const Takeover::Decision t = takeover_.update(judged);
  if (!t.dwa) {
    d.controller = Controller::kDqn;
    d.cmd = dqn;
    ++dqn_steps_;
    return d;
  }
  if (t.new_takeover) assist_.restartProgress();  // progress is judged from the takeover on
  d.reason = takeover_.reason(judged, t);
  if (judged < d.closest) d.reason += " (the DQN's command would bring it there)";
  const Pose2D& p = *in.pose;
  const Point ahead{p.x + std::cos(p.yaw), p.y + std::sin(p.yaw)};
  // takeover_target away: no goal to steer for, so the planner's way out is away from the closest obstacle
  d.assist = assistCommand(in, goal_ ? *goal_ : ahead, goal_.has_value() && params_.takeover_to_goal, false);
  d.controller = controllerOf(d.assist->mode);
  d.cmd = d.assist->cmd;
  ++dwa_steps_;
  return d;
}

DriveHome Arbitration::startDriveHome(Point target, double tolerance, double timeout) {
  assist_.reset();
  return DriveHome(target, driveHomeLimits(tolerance, timeout, params_));
}

DriveHomeDecision Arbitration::driveHomeStep(DriveHome& home, const DriveHomeStep& step, const ArbiterInput& in) {
  home.observe(step.pose);
  DriveHomeDecision out = driveHomeDecision(home, step, in);
  if (out.outcome == DriveHomeOutcome::kContinue) home.drove(out.decision.reason);
  return out;
}

DriveHomeDecision Arbitration::driveHomeDecision(DriveHome& home, const DriveHomeStep& step, const ArbiterInput& in) {
  DriveHomeDecision out;
  out.decision.controller = Controller::kDriveHome;
  out.decision.closest = closestReturn(in.scan);
  if (in.hold && !step.preempt_requested) {
    out.decision = held(*in.hold, out.decision.closest);
    return out;
  }
  out.outcome = home.judge(step, assist_);
  if (out.outcome != DriveHomeOutcome::kContinue) return out;
  if (!step.fresh || !in.pose) {
    out.decision.reason = in.stale ? *in.stale : "no robot pose";
    return out;
  }
  out.decision.assist = assistCommand(in, home.target(), true, true);
  out.decision.cmd = out.decision.assist->cmd;
  const AssistMode mode = out.decision.assist->mode;
  out.decision.reason = mode == AssistMode::kPlan ? "drive_home" : modeName(mode);
  return out;
}

}  // namespace tb_dwa_assist
