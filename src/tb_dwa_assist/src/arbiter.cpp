#include "tb_dwa_assist/arbiter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace tb_dwa_assist {

double closestReturn(const ScanView& scan) {
  if (scan.ranges == nullptr) return 1e9;
  double best = scan.range_max;
  for (std::size_t i = 0; i < scan.count; ++i) {
    const float r = scan.ranges[i];
    if (std::isfinite(r) && r >= scan.range_min && r <= scan.range_max) best = std::min(best, double(r));
  }
  return best;
}

double closestAfter(const ScanView& scan, Velocity cmd, double seconds, double sensor_x) {
  if (scan.ranges == nullptr) return 1e9;
  // Where the LiDAR will be, in the frame of base_footprint now, at each sample of the unicycle arc.
  std::vector<Point> sensors;
  const int n = std::max(1, int(std::ceil(seconds / 0.05 - 1e-9)));
  for (int k = 1; k <= n; ++k) {
    const double t = seconds * k / n, th = cmd.w * t;
    const double x = std::abs(cmd.w) > 1e-9 ? cmd.v / cmd.w * std::sin(th) : cmd.v * t;
    const double y = std::abs(cmd.w) > 1e-9 ? cmd.v / cmd.w * (1.0 - std::cos(th)) : 0.0;
    sensors.push_back({x + sensor_x * std::cos(th), y + sensor_x * std::sin(th)});
  }
  double best = scan.range_max;
  for (const Point& q : scanPoints(scan, {}, sensor_x))
    for (const Point& s : sensors) best = std::min(best, distance(q, s));
  return best;
}

std::vector<Point> scanPoints(const ScanView& scan, const Pose2D& pose, double sensor_x) {
  std::vector<Point> pts;
  const double sx = pose.x + sensor_x * std::cos(pose.yaw), sy = pose.y + sensor_x * std::sin(pose.yaw);
  for (std::size_t i = 0; i < scan.count; ++i) {
    const double r = scan.ranges[i];
    if (!std::isfinite(r) || r < scan.range_min || r > scan.range_max) continue;
    const double a = pose.yaw + scan.angle_min + double(i) * scan.angle_increment;
    pts.push_back({sx + r * std::cos(a), sy + r * std::sin(a)});
  }
  return pts;
}

const char* modeName(AssistMode mode) {
  switch (mode) {
    case AssistMode::kPlan:
      return "plan";
    case AssistMode::kRecovery:
      return "recovery";
    case AssistMode::kRotate:
      return "rotate";
  }
  return "?";
}

namespace {
// Driving home the episode is over: a scan range under the DQN's collision distance ends nothing, and only the
// body must stay clear. The takeover's LiDAR clearance would shut the robot out of gaps A* routes it through.
DwaConfig homeDwa(const ArbiterParams& params) {
  DwaConfig c = params.dwa;
  c.footprint.sensor_radius = params.home_sensor_clearance;
  return c;
}
}  // namespace

AssistController::AssistController(const ArbiterParams& params)
    : params_(params), planner_(params.dwa), home_planner_(homeDwa(params)), stuck_(params.stuck_time, 0.05) {}

void AssistController::setMap(Grid map) {
  inflated_ = map.inflated(params_.inflation);
  clearance_ = map.distanceField();
  map_ = std::move(map);
  path_.reset();
}

bool AssistController::reachable(Point from, Point to) const {
  return planPath(inflated_, from, to, PathCost{&clearance_, params_.path_clearance, 5.0}).has_value();
}

void AssistController::restartProgress() {
  stuck_.reset();
  recovery_until_ = 0.0;
  escape_.reset();
  backing_up_ = false;
}

void AssistController::reset() {
  restartProgress();
  rotate_sign_ = 0.0;
  rotate_blocked_ = false;
  path_.reset();
}

AssistCommand AssistController::command(const AssistInput& in) {
  AssistCommand out;
  const Pose2D& pose = in.pose;
  Point target = in.target;
  const DwaPlanner& planner = in.drive_home ? home_planner_ : planner_;
  const DwaConfig& c = planner.config();
  ObstacleField field({pose.x, pose.y}, params_.local_radius, params_.local_resolution);
  const std::vector<Point> returns = scanPoints(in.scan, pose, c.footprint.sensor_x);
  field.addMap(map_, returns);
  field.addPoints(returns);
  field.build();
  // Once backing out of the clearance, go on until a margin beyond it: stopping on its edge leaves the next noisy
  // scan to put the robot back inside.
  const double below = backing_up_ ? params_.backup_margin : 0.0;
  const auto back = backUpCommand(pose, field, c.footprint, params_.backup_speed, params_.backup_check, c.dt, below);
  backing_up_ = back.has_value();
  if (back) {
    out.mode = AssistMode::kRecovery;  // facing the obstacle inside the clearance: straight back leads out
    out.cmd = *back;
    return out;
  }
  if (in.now < recovery_until_) {  // keep moving out, or turning toward free space, for a while once stuck
    out.mode = AssistMode::kRecovery;
    // Re-choosing the way out every step swings between ways that undo each other (ahead-left, back-right).
    const bool keep = escape_ && !deepens(simulateArc(pose, *escape_, c.period, c.dt), field, c.footprint);
    out.cmd = keep ? *escape_ : safeTurn(pose, field, recovery_w_, c);
    return out;
  }
  if (!map_.empty() && in.has_goal) {
    if (!path_ || path_goal_.x != target.x || path_goal_.y != target.y || ++replan_counter_ % 10 == 0) {
      path_ = planPath(inflated_, {pose.x, pose.y}, target, PathCost{&clearance_, params_.path_clearance, 5.0});
      path_goal_ = target;
    }
    out.no_path = !path_;
    if (path_)
      target = lookaheadPoint(*path_, {pose.x, pose.y}, params_.lookahead, &inflated_, params_.inflation + 0.03);
  }
  if (!in.has_goal) {
    // No goal to make progress on: the way to hand back is away from the closest obstacle, not on through it.
    const Point away = field.awayFrom(
        {pose.x + c.footprint.sensor_x * std::cos(pose.yaw), pose.y + c.footprint.sensor_x * std::sin(pose.yaw)});
    if (away.x != 0.0 || away.y != 0.0) target = {pose.x + away.x, pose.y + away.y};
  }
  out.steered = target;
  if (in.drive_home && params_.rotate_threshold > 0.0) {
    const double error = wrapAngle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.yaw);
    if (std::abs(error) <= params_.rotate_threshold) rotate_blocked_ = false;
    if (std::abs(error) > params_.rotate_threshold && !rotate_blocked_) {
      // Keep the direction once turning: near a wall the short way can be blocked (the off-centre LiDAR swings
      // toward it), and re-choosing the short way every period would swing back and forth forever.
      const double sign = rotate_sign_ != 0.0 ? rotate_sign_ : (error > 0.0 ? 1.0 : -1.0);
      const Velocity turn = safeTurn(pose, field, sign * params_.recovery_turn, c);
      const bool reversed = rotate_sign_ != 0.0 && turn.w * rotate_sign_ < 0.0;
      if (turn.w != 0.0 && !reversed) {
        rotate_sign_ = turn.w > 0.0 ? 1.0 : -1.0;
        out.mode = AssistMode::kRotate;
        out.cmd = turn;
        return out;
      }
      // Blocked both ways (in a corner the LiDAR swings into one wall or the other): turning in place cannot face
      // the path from here, so the planner's arcs, which also move the robot, drive until it faces the path.
      rotate_blocked_ = true;
    }
  }
  rotate_sign_ = 0.0;
  out.plan = planner.plan(pose, in.current, target, field);
  // Progress is judged on the final target (the look-ahead point moves with the robot), along the path when there
  // is one: in the maze the way home first leads away from it.
  const double to_go =
      path_ ? remainingLength(*path_, {pose.x, pose.y}) : std::hypot(in.target.x - pose.x, in.target.y - pose.y);
  const bool stuck = in.has_goal && stuck_.update(in.now, to_go);
  if (!out.plan->found || stuck) {
    std::vector<double> ranges(in.scan.ranges, in.scan.ranges + in.scan.count);
    const Velocity rec = recoveryCommand(ranges.data(), int(ranges.size()), in.scan.angle_min, in.scan.angle_increment,
                                         params_.recovery_turn);
    out.mode = AssistMode::kRecovery;
    escape_.reset();
    // Driving home only: during a takeover the way out is the hand-back, and a move out held for a second took
    // the robot in and out of the takeover distance (24 takeovers per episode instead of 7, a third of the goals).
    if (in.drive_home && params_.escape_speed > 0.0 && gapAt(pose, field, c.footprint) < params_.escape_gap) {
      const double duration = std::max(params_.recovery_time, c.period);
      escape_ = escapeCommand(pose, field, c.footprint, params_.escape_speed, params_.recovery_turn, duration, c.dt);
    }
    if (stuck || escape_) {
      stuck_.reset();
      recovery_until_ = in.now + params_.recovery_time;
      recovery_w_ = rec.w;
    }
    out.cmd = escape_ ? *escape_ : safeTurn(pose, field, rec.w, c);
    return out;
  }
  out.cmd = out.plan->cmd;
  return out;
}

// Turning in place swings the off-centre LiDAR: turn the preferred way if that keeps the footprint clear over one
// period, else the other way, else stay still.
Velocity AssistController::safeTurn(const Pose2D& pose, const ObstacleField& field, double w,
                                    const DwaConfig& c) const {
  const Footprint& fp = c.footprint;
  const double now_gap = gapAt(pose, field, fp);
  for (double sign : {1.0, -1.0}) {
    const double turn = sign * w;
    const Pose2D next{pose.x, pose.y, pose.yaw + turn * c.period};
    const double gap = gapAt(next, field, fp);
    if (gap > 0.0 || gap >= now_gap) return Velocity{0.0, turn};
  }
  return Velocity{};
}

const char* outcomeName(DriveHomeOutcome outcome) {
  switch (outcome) {
    case DriveHomeOutcome::kContinue:
      return "";
    case DriveHomeOutcome::kReached:
      return "reached";
    case DriveHomeOutcome::kPreempted:
      return "preempted";
    case DriveHomeOutcome::kTimeJump:
      return "time_jump";
    case DriveHomeOutcome::kNoSensors:
      return "no_sensors";
    case DriveHomeOutcome::kTimeout:
      return "timeout";
    case DriveHomeOutcome::kNoPath:
      return "no_path";
  }
  return "?";
}

DriveClock::Elapsed DriveClock::step(double sim, double wall, bool held) {
  if (held) held_sim_ += sim - last_sim_, held_wall_ += wall - last_wall_;
  last_sim_ = sim, last_wall_ = wall;
  return {sim - start_sim_ - held_sim_, wall - start_wall_ - held_wall_};
}

DriveHomeLimits driveHomeLimits(double tolerance, double timeout, const ArbiterParams& p) {
  DriveHomeLimits limits;
  limits.tolerance = tolerance > 0 ? tolerance : p.home_tolerance;
  limits.timeout = timeout > 0 ? timeout : p.home_timeout;
  limits.no_sensor_abort = p.no_sensor_abort;
  limits.wall_limit = std::max(30.0, limits.timeout * 5);
  return limits;
}

DriveHomeOutcome judgeDriveHome(const DriveHomeStatus& s, const DriveHomeLimits& limits) {
  if (s.preempt_requested) return DriveHomeOutcome::kPreempted;
  // The simulator restarted: the robot is somewhere else, the caller decides again.
  if (s.time_jumped) return DriveHomeOutcome::kTimeJump;
  if (s.fresh && s.remaining <= limits.tolerance) return DriveHomeOutcome::kReached;
  if (s.since_fresh_wall > limits.no_sensor_abort) return DriveHomeOutcome::kNoSensors;
  if (s.elapsed > limits.timeout || s.elapsed_wall > limits.wall_limit)
    return s.fresh ? DriveHomeOutcome::kTimeout : DriveHomeOutcome::kNoSensors;
  return DriveHomeOutcome::kContinue;
}

DriveHomeOutcome DriveHome::judge(const DriveHomeStep& step, const AssistController& assist) {
  DriveHomeStatus& s = status_;
  s.fresh = step.fresh;
  if (step.fresh) fresh_at_ = step.elapsed_wall;
  s.remaining = step.pose ? std::hypot(target_.x - step.pose->x, target_.y - step.pose->y) : 1e9;
  s.preempt_requested = step.preempt_requested;
  s.time_jumped = step.time_jumped;
  s.since_fresh_wall = step.elapsed_wall - fresh_at_;
  s.elapsed = step.elapsed;
  s.elapsed_wall = step.elapsed_wall;
  const DriveHomeOutcome outcome = judgeDriveHome(s, limits_);
  if (outcome == DriveHomeOutcome::kContinue && s.fresh && step.pose && assist.hasMap() &&
      !assist.reachable({step.pose->x, step.pose->y}, target_))
    return DriveHomeOutcome::kNoPath;
  return outcome;
}

std::string DriveHome::failureText(DriveHomeOutcome outcome) const {
  char text[200];
  const Pose2D from = start_.value_or(Pose2D{NAN, NAN, NAN});
  std::snprintf(text, sizeof text,
                "drive home to (%.2f, %.2f) failed (%s) from (%.2f, %.2f, %.2f rad), %.2f m left, %s", target_.x,
                target_.y, outcomeName(outcome), from.x, from.y, from.yaw, status_.remaining, controller_.c_str());
  return text;
}

}  // namespace tb_dwa_assist
