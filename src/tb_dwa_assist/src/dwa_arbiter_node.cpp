// dwa_arbiter: passes the DQN's command through, or the DWA's when the closest obstacle is within the takeover
// distance (paper §3.4, Fig. 3b); drives the robot home between episodes. Only message, parameter and time
// conversion lives here; planning is the tb_dwa_core library.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tb_msgs/ArbiterState.h>
#include <tb_msgs/DriveHomeAction.h>
#include <tb_msgs/DwaCandidates.h>
#include <tf2/utils.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/transform_listener.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>

#include "tb_dwa_assist/astar.hpp"
#include "tb_dwa_assist/dwa.hpp"
#include "tb_dwa_assist/stuck.hpp"

namespace tb = tb_dwa_assist;

namespace {

tb::Limits readLimits(ros::NodeHandle& nh, const std::string& ns, tb::Limits d) {
  nh.param(ns + "/min_v", d.min_v, d.min_v);
  nh.param(ns + "/max_v", d.max_v, d.max_v);
  nh.param(ns + "/max_w", d.max_w, d.max_w);
  nh.param(ns + "/acc_v", d.acc_v, d.acc_v);
  nh.param(ns + "/acc_w", d.acc_w, d.acc_w);
  return d;
}

bool finite(const geometry_msgs::Twist& t) { return std::isfinite(t.linear.x) && std::isfinite(t.angular.z); }

}  // namespace

class Arbiter {
 public:
  Arbiter(ros::NodeHandle& nh, ros::NodeHandle& pnh) : nh_(nh), tf_listener_(tf_buffer_) {
    tb::DwaConfig c;
    c.planner = readLimits(pnh, "planner", c.planner);
    c.robot = readLimits(pnh, "robot", c.robot);
    pnh.param("period", c.period, c.period);
    pnh.param("horizon", c.horizon, c.horizon);
    pnh.param("dt", c.dt, c.dt);
    pnh.param("v_samples", c.v_samples, c.v_samples);
    pnh.param("w_samples", c.w_samples, c.w_samples);
    pnh.param("c1", c.c1, c.c1);
    pnh.param("c2", c.c2, c.c2);
    pnh.param("c3", c.c3, c.c3);
    pnh.param("c4", c.c4, c.c4);
    pnh.param("robot_radius", c.footprint.radius, c.footprint.radius);
    // The DQN ends an episode when a scan range drops below its collision distance, measured from the LiDAR 3.2 cm
    // behind the centre: keep that disc clear too, not just the body.
    pnh.param("sensor_x", c.footprint.sensor_x, -0.032);
    pnh.param("sensor_clearance", c.footprint.sensor_radius, 0.135);
    sensor_x_ = c.footprint.sensor_x;
    pnh.param("clearance_cap", c.clearance_cap, c.clearance_cap);
    planner_.emplace(c);
    pnh.param("takeover_distance", takeover_, 0.17);
    pnh.param("sensor_timeout", sensor_timeout_, 0.5);
    pnh.param("wall_timeout", wall_timeout_, 1.0);
    pnh.param("lookahead", lookahead_, 0.4);
    pnh.param("inflation", inflation_, c.footprint.radius + 0.035);
    pnh.param("local_radius", local_radius_, 0.8);
    pnh.param("local_resolution", local_resolution_, 0.01);
    pnh.param("occupied_threshold", occupied_threshold_, 65);
    std::string unknown;
    pnh.param<std::string>("unknown_cells", unknown, "free");
    if (unknown != "free" && unknown != "occupied") {
      ROS_WARN("~unknown_cells: expected 'free' or 'occupied', got '%s'; using 'free'", unknown.c_str());
      unknown = "free";
    }
    unknown_ = unknown == "free" ? tb::UnknownPolicy::kFree : tb::UnknownPolicy::kOccupied;
    pnh.param<std::string>("map_frame", map_frame_, "map");
    pnh.param<std::string>("base_frame", base_frame_, "base_footprint");
    pnh.param<std::string>("odom_frame", odom_frame_, "odom");
    pnh.param("home_tolerance", home_tolerance_, 0.1);
    pnh.param("home_timeout", home_timeout_, 120.0);
    pnh.param("stuck_time", stuck_time_, 3.0);
    pnh.param("recovery_turn", recovery_turn_, 1.0);
    pnh.param("sync_to_clock", sync_to_clock_, true);
    pnh.param("recovery_time", recovery_time_, 1.0);
    pnh.param("path_clearance", path_clearance_, 0.35);
    pnh.param("backup_speed", backup_speed_, 0.05);
    pnh.param("rotate_threshold", rotate_threshold_, 1.0);
    pnh.param("backup_check", backup_check_, 0.4);
    pnh.param("no_sensor_abort", no_sensor_abort_, 10.0);
    stuck_ = tb::StuckDetector(stuck_time_, 0.05);

    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
    state_pub_ = nh.advertise<tb_msgs::ArbiterState>("dwa/state", 20);
    candidates_pub_ = nh.advertise<tb_msgs::DwaCandidates>("dwa/candidates", 5);
    ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    map_sub_ = nh.subscribe("map", 1, &Arbiter::onMap, this);
    scan_sub_ = nh.subscribe("scan", 5, &Arbiter::onScan, this, fast);
    odom_sub_ = nh.subscribe("odom", 20, &Arbiter::onOdom, this, fast);
    goal_sub_ = nh.subscribe("goal", 5, &Arbiter::onGoal, this);
    dqn_sub_ = nh.subscribe("dql/cmd_vel", 20, &Arbiter::onDqn, this, fast);
    // Only to know when map -> odom last arrived (tf2's buffer keeps stamps, not arrival times).
    tf_sub_ = nh.subscribe("/tf", 100, &Arbiter::onTf, this);
    tf_static_sub_ = nh.subscribe("/tf_static", 10, &Arbiter::onTfStatic, this);
    startActionServer();
  }

  ~Arbiter() { action_->shutdown(); }  // join the drive-home thread before the state it uses goes away

 private:
  // --- inputs ---------------------------------------------------------------------------------------------------
  void onMap(const nav_msgs::OccupancyGridConstPtr& m) {
    try {
      const auto& o = m->info.origin;
      if (std::abs(tf2::getYaw(o.orientation)) > 1e-6)
        throw std::invalid_argument("map: rotated origins are not supported");
      tb::Grid grid =
          tb::Grid::fromOccupancy(static_cast<int>(m->info.width), static_cast<int>(m->info.height), m->info.resolution,
                                  {o.position.x, o.position.y}, m->data, occupied_threshold_, unknown_);
      tb::Grid inflated = grid.inflated(inflation_);
      std::vector<float> clearance = grid.distanceField();
      std::lock_guard<std::mutex> lock(mutex_);
      map_ = std::move(grid);
      inflated_ = std::move(inflated);
      clearance_ = std::move(clearance);
      path_.reset();
      ROS_INFO("dwa_arbiter: map %ux%u at %.3f m", m->info.width, m->info.height, m->info.resolution);
    } catch (const std::invalid_argument& e) {
      ROS_ERROR("dwa_arbiter: /map rejected: %s (keeping the previous map)", e.what());
    }
  }

  void onScan(const sensor_msgs::LaserScanConstPtr& s) {
    if (!(s->angle_increment != 0.0) || !std::isfinite(s->angle_increment) || s->ranges.empty()) {
      ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /scan with angle_increment %g and %zu ranges ignored", s->angle_increment,
                        s->ranges.size());
      return;
    }
    bool jumped = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (scan_ && s->header.stamp < scan_->header.stamp &&
          (scan_->header.stamp - ros::Time::now()).toSec() <= 1.0) {  // the clock did not go back: a late message
        ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /scan at %.3f is older than the last one (%.3f): out of order, dropped",
                          s->header.stamp.toSec(), scan_->header.stamp.toSec());
        return;
      }
      jumped = scan_ && s->header.stamp < scan_->header.stamp;
      if (jumped) {
        // A restarted simulator starts its clock again: what was learnt about the old timeline means nothing now.
        ROS_WARN("dwa_arbiter: /scan went back in time by %.3f s (simulator restarted?): starting over",
                 (scan_->header.stamp - s->header.stamp).toSec());
        used_scan_ = ros::Time();
        if (odom_ && odom_->header.stamp > s->header.stamp) odom_.reset();  // from the old clock
        stuck_.reset();
        recovery_until_ = 0.0;
        rotate_sign_ = 0.0;
        path_.reset();
        dwa_in_charge_ = false;
        time_jumped_ = true;
      }
      scan_ = s;
      scan_wall_ = ros::WallTime::now();
      scan_cv_.notify_all();
    }
    if (jumped) {
      // actionlib drops goals stamped before its current one as already preempted: on the new clock every goal
      // would be. A fresh server forgets the old timeline (a drive home in progress ends with "time_jump" first).
      action_->shutdown();
      startActionServer();
    }
  }

  void startActionServer() {
    action_ = std::make_unique<actionlib::SimpleActionServer<tb_msgs::DriveHomeAction>>(
        nh_, "drive_home", [this](const tb_msgs::DriveHomeGoalConstPtr& g) { driveHome(g); }, false);
    action_->start();
  }

  void onTf(const tf2_msgs::TFMessageConstPtr& m) { noteMapToOdom(*m, false); }
  void onTfStatic(const tf2_msgs::TFMessageConstPtr& m) { noteMapToOdom(*m, true); }

  void noteMapToOdom(const tf2_msgs::TFMessage& m, bool is_static) {
    for (const auto& t : m.transforms) {
      if (t.child_frame_id != odom_frame_ || t.header.frame_id != map_frame_) continue;
      std::lock_guard<std::mutex> lock(mutex_);
      map_odom_static_ = map_odom_static_ || is_static;
      map_odom_wall_ = ros::WallTime::now();
    }
  }

  void onOdom(const nav_msgs::OdometryConstPtr& o) {
    if (!std::isfinite(o->twist.twist.linear.x) || !std::isfinite(o->twist.twist.angular.z)) return;
    std::lock_guard<std::mutex> lock(mutex_);
    odom_ = o;
    odom_wall_ = ros::WallTime::now();
    scan_cv_.notify_all();
  }

  void onGoal(const geometry_msgs::PoseStampedConstPtr& g) {
    geometry_msgs::PoseStamped in_map;
    try {
      // Wall-time polling: in lockstep sim time stands still, so tf's own timeout would never expire.
      geometry_msgs::PoseStamped at_latest = *g;
      for (int i = 0; i < 20 && !tf_buffer_.canTransform(map_frame_, g->header.frame_id, g->header.stamp); ++i) {
        ros::WallDuration(0.005).sleep();
      }
      if (!tf_buffer_.canTransform(map_frame_, g->header.frame_id, g->header.stamp))
        at_latest.header.stamp = ros::Time(0);
      in_map = tf_buffer_.transform(at_latest, map_frame_);
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /goal in '%s' not usable in '%s': %s", g->header.frame_id.c_str(),
                        map_frame_.c_str(), e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    goal_ = tb::Point{in_map.pose.position.x, in_map.pose.position.y};
    path_.reset();
  }

  void onDqn(const geometry_msgs::Twist& dqn) {
    if (driving_home_) return;  // the DQN is not in charge while driving home
    bool answered = true;
    if (sync_to_clock_) {
      // Lockstep: each command answers one new scan. Decide on that scan (and the odometry of the same instant),
      // never on the one the previous decision used: topics arrive on separate connections, in any order. None
      // within the wait means the simulator is not stepping (its /clock stops with it, so sim-time ages cannot say).
      std::unique_lock<std::mutex> lock(mutex_);
      answered = scan_cv_.wait_for(lock, std::chrono::milliseconds(500), [&] {
        return scan_ && scan_->header.stamp > used_scan_ && odom_ && odom_->header.stamp >= scan_->header.stamp;
      });
    }
    tb_msgs::ArbiterState state;
    state.dqn_cmd = dqn;
    geometry_msgs::Twist out;
    std::string why;
    std::optional<tb::Pose2D> pose = robotPose(&why, scanStamp());
    std::lock_guard<std::mutex> lock(mutex_);
    if (driving_home_) return;  // drive-home started while this command waited
    if (scan_) used_scan_ = scan_->header.stamp;
    state.header.stamp = used_scan_;  // the scan this decision answers: the agent pairs them by stamp
    const double closest = closestObstacle();
    state.closest_obstacle = closest;
    if (!finite(dqn)) {
      state.controller = "stop";
      state.reason = "non-finite DQN command";
      ROS_WARN_THROTTLE(2.0, "dwa_arbiter: non-finite /dql/cmd_vel refused");
    } else if (!answered || !sensorsFresh(&why) || !pose) {
      state.controller = "stop";
      state.reason = answered ? why : "no new /scan and /odom within 0.5 s (wall) of the command";
      ROS_ERROR_THROTTLE(2.0, "dwa_arbiter: stopping: %s", state.reason.c_str());
    } else if (closest <= takeover_ + 1e-6) {  // the scan is float32: 0.17 must count as 0.17
      if (!dwa_in_charge_) {
        ++takeovers_;
        stuck_.reset();  // progress is judged from the takeover on
        recovery_until_ = 0.0;
      }
      dwa_in_charge_ = true;
      state.controller = "dwa";
      state.reason = "closest " + std::to_string(closest) + " <= " + std::to_string(takeover_);
      out = dwaCommand(*pose, goal_ ? *goal_ : aheadOf(*pose), &state.controller, goal_.has_value());
      ++dwa_steps_;
    } else {
      dwa_in_charge_ = false;
      state.controller = "dqn";
      out = dqn;
      ++dqn_steps_;
    }
    publish(out, state);
  }

  // --- helpers: called with mutex_ held, except scanStamp() and robotPose(), which must be called without it
  // --------------------------------------------------------------------------------------
  double closestObstacle() const {
    if (!scan_) return 1e9;
    double best = scan_->range_max;
    for (float r : scan_->ranges) {
      if (std::isfinite(r) && r >= scan_->range_min && r <= scan_->range_max) best = std::min(best, double(r));
    }
    return best;
  }

  bool sensorsFresh(std::string* why) const {
    const ros::Time now = ros::Time::now();
    if (!scan_ || (now - scan_->header.stamp).toSec() > sensor_timeout_) {
      *why = "no /scan younger than " + std::to_string(sensor_timeout_) + " s";
      return false;
    }
    if (!odom_ || (now - odom_->header.stamp).toSec() > sensor_timeout_) {
      *why = "no /odom younger than " + std::to_string(sensor_timeout_) + " s";
      return false;
    }
    // With a simulator's clock, sim time stops when the simulator dies and every stamp stays "young": ask the wall
    // clock too. In lockstep nothing arrives between commands; there the wait for the answering scan decides.
    const ros::WallTime wall = ros::WallTime::now();
    if (!sync_to_clock_ &&
        ((wall - scan_wall_).toSec() > wall_timeout_ || (wall - odom_wall_).toSec() > wall_timeout_)) {
      *why = "no /scan and /odom received for " + std::to_string(wall_timeout_) + " s (wall)";
      return false;
    }
    if (!map_odom_wall_.isZero() && !map_odom_static_ && (wall - map_odom_wall_).toSec() > wall_timeout_) {
      *why = "no tf " + map_frame_ + " -> " + odom_frame_ + " for " + std::to_string(wall_timeout_) +
             " s (wall): is SLAM running?";
      return false;
    }
    return true;
  }

  ros::Time scanStamp() {
    std::lock_guard<std::mutex> lock(mutex_);
    return scan_ ? scan_->header.stamp : ros::Time(0);
  }

  // The robot in the map frame at `at` (the scan's time): odom -> base at that time composed with the latest
  // map -> odom. SLAM's correction only changes at its updates (GMapping holds it between them), so waiting for a
  // map -> odom dated after the scan would only add latency. Without an odom frame, map -> base itself.
  std::optional<tb::Pose2D> robotPose(std::string* why, ros::Time at = ros::Time(0)) {
    const bool odom = tf_buffer_._frameExists(odom_frame_);
    const std::optional<tb::Pose2D> base = freshPose(odom ? odom_frame_ : map_frame_, at, why);
    if (!base || !odom) return base;
    try {
      const auto c = tf_buffer_.lookupTransform(map_frame_, odom_frame_, ros::Time(0)).transform;
      const double cyaw = tf2::getYaw(c.rotation);
      return tb::Pose2D{c.translation.x + std::cos(cyaw) * base->x - std::sin(cyaw) * base->y,
                        c.translation.y + std::sin(cyaw) * base->x + std::cos(cyaw) * base->y,
                        tb::wrapAngle(cyaw + base->yaw)};
    } catch (const tf2::TransformException& e) {
      *why = std::string("tf: ") + e.what();
      return std::nullopt;
    }
  }

  // base_frame in `frame` at `at`, waiting a little in wall time for it (in lockstep sim time stands still, so
  // tf's own timeouts would never expire), else the latest; nothing if that is older than sensor_timeout.
  std::optional<tb::Pose2D> freshPose(const std::string& frame, ros::Time at, std::string* why) {
    try {
      for (int i = 0; i < 20 && !at.isZero() && !tf_buffer_.canTransform(frame, base_frame_, at); ++i) {
        ros::WallDuration(0.005).sleep();
      }
      if (!at.isZero() && !tf_buffer_.canTransform(frame, base_frame_, at)) at = ros::Time(0);
      const auto t = tf_buffer_.lookupTransform(frame, base_frame_, at);
      if ((ros::Time::now() - t.header.stamp).toSec() > sensor_timeout_ && !t.header.stamp.isZero()) {
        *why = "tf " + frame + " -> " + base_frame_ + " older than " + std::to_string(sensor_timeout_) + " s";
        return std::nullopt;
      }
      return tb::Pose2D{t.transform.translation.x, t.transform.translation.y, tf2::getYaw(t.transform.rotation)};
    } catch (const tf2::TransformException& e) {
      *why = std::string("tf: ") + e.what();
      return std::nullopt;
    }
  }

  tb::Point aheadOf(const tb::Pose2D& p) const { return {p.x + std::cos(p.yaw), p.y + std::sin(p.yaw)}; }

  std::vector<tb::Point> scanPoints(const tb::Pose2D& pose) const {
    std::vector<tb::Point> pts;
    if (!scan_) return pts;
    // Ranges are measured from the LiDAR, sensor_x ahead of base_footprint (-3.2 cm on the Burger).
    const double sx = pose.x + sensor_x_ * std::cos(pose.yaw), sy = pose.y + sensor_x_ * std::sin(pose.yaw);
    for (size_t i = 0; i < scan_->ranges.size(); ++i) {
      const double r = scan_->ranges[i];
      if (!std::isfinite(r) || r < scan_->range_min || r > scan_->range_max) continue;
      const double a = pose.yaw + scan_->angle_min + i * scan_->angle_increment;
      pts.push_back({sx + r * std::cos(a), sy + r * std::sin(a)});
    }
    return pts;
  }

  // has_goal: the target is a real goal (plan a path to it, judge progress on it); else a point ahead of the robot.
  // rotate_first (driving home): facing away from the path, turn in place toward it before the DWA drives, as a
  // rotation shim does; the DWA alone creeps along walls when the path starts behind the robot.
  geometry_msgs::Twist dwaCommand(const tb::Pose2D& pose, tb::Point target, std::string* controller,
                                  bool has_goal = true, bool rotate_first = false) {
    const tb::Point final_target = target;
    const double t_now = ros::Time::now().toSec();
    tb::ObstacleField field({pose.x, pose.y}, local_radius_, local_resolution_);
    field.addMap(map_);
    field.addPoints(scanPoints(pose));
    field.build();
    if (const auto back = tb::backUpCommand(pose, field, planner_->config().footprint, backup_speed_, backup_check_,
                                            planner_->config().dt)) {
      *controller = "recovery";  // backing out of the clearance: no forward arc can leave it
      geometry_msgs::Twist out;
      out.linear.x = back->v;
      return out;
    }
    if (t_now < recovery_until_) {  // keep turning toward free space for a while once stuck
      *controller = "recovery";
      return safeTurn(pose, field, recovery_w_);
    }
    if (!map_.empty() && has_goal) {
      if (!path_ || path_goal_.x != target.x || path_goal_.y != target.y || ++replan_counter_ % 10 == 0) {
        path_ = tb::planPath(inflated_, {pose.x, pose.y}, target, tb::PathCost{&clearance_, path_clearance_, 5.0});
        path_goal_ = target;
        if (!path_)
          ROS_WARN_THROTTLE(5.0, "dwa_arbiter: no path to (%.2f, %.2f); steering straight", target.x, target.y);
      }
      if (path_) target = tb::lookaheadPoint(*path_, {pose.x, pose.y}, lookahead_, &inflated_, inflation_ + 0.03);
    }
    if (rotate_first && rotate_threshold_ > 0.0) {
      const double error = tb::wrapAngle(std::atan2(target.y - pose.y, target.x - pose.x) - pose.yaw);
      if (std::abs(error) > rotate_threshold_) {
        // Keep the direction once turning: near a wall the short way can be blocked (the off-centre LiDAR swings
        // toward it), and re-choosing the short way every period would swing back and forth forever.
        const double sign = rotate_sign_ != 0.0 ? rotate_sign_ : (error > 0.0 ? 1.0 : -1.0);
        const geometry_msgs::Twist turn = safeTurn(pose, field, sign * recovery_turn_);
        if (turn.angular.z != 0.0) {
          rotate_sign_ = turn.angular.z > 0.0 ? 1.0 : -1.0;
          *controller = "rotate";
          return turn;
        }
      }
    }
    rotate_sign_ = 0.0;
    const tb::Velocity current{odom_->twist.twist.linear.x, odom_->twist.twist.angular.z};
    const tb::DwaResult r = planner_->plan(pose, current, target, field);
    publishCandidates(pose, target, r);
    geometry_msgs::Twist out;
    // Progress is judged on the final target: the look-ahead point moves with the robot.
    const bool stuck = has_goal && stuck_.update(t_now, std::hypot(final_target.x - pose.x, final_target.y - pose.y));
    if (!r.found || stuck) {
      const auto& s = *scan_;
      std::vector<double> ranges(s.ranges.begin(), s.ranges.end());
      const tb::Velocity rec =
          tb::recoveryCommand(ranges.data(), int(ranges.size()), s.angle_min, s.angle_increment, recovery_turn_);
      *controller = "recovery";
      if (stuck) {
        stuck_.reset();
        recovery_until_ = t_now + recovery_time_;
        recovery_w_ = rec.w;
      }
      return safeTurn(pose, field, rec.w);
    }
    out.linear.x = r.cmd.v;
    out.angular.z = r.cmd.w;
    return out;
  }

  // Turning in place swings the off-centre LiDAR: turn the preferred way if that keeps the footprint clear over one
  // period, else the other way, else stay still.
  geometry_msgs::Twist safeTurn(const tb::Pose2D& pose, const tb::ObstacleField& field, double w) const {
    geometry_msgs::Twist out;
    const tb::Footprint& fp = planner_->config().footprint;
    const double now_gap = tb::gapAt(pose, field, fp);
    for (double sign : {1.0, -1.0}) {
      const double turn = sign * w;
      const tb::Pose2D next{pose.x, pose.y, pose.yaw + turn * planner_->config().period};
      const double gap = tb::gapAt(next, field, fp);
      if (gap > 0.0 || gap >= now_gap) {
        out.angular.z = turn;
        return out;
      }
    }
    return out;
  }

  // For views (live_view, bags): every scored arc, so where the DWA looked and what it chose can be drawn.
  void publishCandidates(const tb::Pose2D& pose, const tb::Point& target, const tb::DwaResult& r) {
    if (candidates_pub_.getNumSubscribers() == 0) return;
    tb_msgs::DwaCandidates msg;
    msg.header.stamp = scan_ ? scan_->header.stamp : ros::Time::now();
    msg.header.frame_id = map_frame_;
    msg.start.x = pose.x;
    msg.start.y = pose.y;
    msg.start.theta = pose.yaw;
    msg.horizon = planner_->config().horizon;
    for (const auto& c : r.candidates) {
      msg.v.push_back(c.vel.v);
      msg.w.push_back(c.vel.w);
      msg.admissible.push_back(c.admissible);
    }
    msg.best = r.found ? r.best : -1;
    msg.target.x = target.x;
    msg.target.y = target.y;
    candidates_pub_.publish(msg);
  }

  void publish(const geometry_msgs::Twist& out, tb_msgs::ArbiterState& state) {
    if (state.header.stamp.isZero()) state.header.stamp = scan_ ? scan_->header.stamp : ros::Time::now();
    state.cmd = out;
    state.takeovers = takeovers_;
    state.dwa_steps = dwa_steps_;
    state.dqn_steps = dqn_steps_;
    cmd_pub_.publish(out);
    state_pub_.publish(state);
  }

  // --- drive home ------------------------------------------------------------------------------------------------
  void driveHome(const tb_msgs::DriveHomeGoalConstPtr& goal) {
    tb_msgs::DriveHomeResult result;
    const tb::Point target{goal->target.x, goal->target.y};
    const double tolerance = goal->tolerance > 0 ? goal->tolerance : home_tolerance_;
    const double timeout = goal->timeout > 0 ? goal->timeout : home_timeout_;
    const ros::Time start = ros::Time::now();
    driving_home_ = true;
    struct Done {
      std::atomic<bool>& flag;
      ~Done() { flag = false; }
    } done{driving_home_};
    {
      std::lock_guard<std::mutex> lock(mutex_);
      path_.reset();
      stuck_.reset();
      recovery_until_ = 0.0;
      rotate_sign_ = 0.0;
      time_jumped_ = false;
    }
    bool answered = true;  // lockstep: the last command was answered by a scan (the simulator is stepping)
    {
      // Decide on a scan taken after the goal arrived: the last one may predate a teleport or the DQN's last step
      // (the pose at its stamp would say "home" when the robot is elsewhere). In lockstep a stop command is what
      // makes the simulator publish the next one.
      std::unique_lock<std::mutex> lock(mutex_);
      const ros::Time before = scan_ ? scan_->header.stamp : ros::Time();
      tb_msgs::ArbiterState state;
      state.controller = "drive_home";
      state.reason = "waiting for a scan after the goal";
      publish(geometry_msgs::Twist(), state);
      answered = scan_cv_.wait_for(lock, std::chrono::milliseconds(500), [&] {
        return scan_ && scan_->header.stamp > before;
      }) || !sync_to_clock_;
    }
    ros::Time last_scan;
    const ros::WallDuration wall_limit(std::max(30.0, timeout * 5));
    const ros::WallTime wall_start = ros::WallTime::now();
    ros::WallTime fresh_at = wall_start;  // when the sensors were last usable
    while (ros::ok()) {
      std::string why;
      const std::optional<tb::Pose2D> pose = robotPose(&why, scanStamp());
      std::unique_lock<std::mutex> lock(mutex_);
      if (scan_) used_scan_ = scan_->header.stamp;
      tb_msgs::ArbiterState state;
      state.controller = "drive_home";
      state.closest_obstacle = closestObstacle();
      geometry_msgs::Twist out;
      if (!answered) why = "no new /scan within 0.5 s (wall) of the last command";
      const bool fresh = answered && sensorsFresh(&why) && pose;
      if (fresh) fresh_at = ros::WallTime::now();
      const double remaining = pose ? std::hypot(target.x - pose->x, target.y - pose->y) : 1e9;
      result.distance = remaining;
      std::string outcome;
      if (action_->isPreemptRequested())
        outcome = "preempted";
      else if (time_jumped_)
        outcome = "time_jump";  // the simulator restarted: the robot is somewhere else, the caller decides again
      else if (fresh && remaining <= tolerance)
        outcome = "reached";
      else if ((ros::WallTime::now() - fresh_at).toSec() > no_sensor_abort_)
        outcome = "no_sensors";
      else if ((ros::Time::now() - start).toSec() > timeout || ros::WallTime::now() - wall_start > wall_limit)
        outcome = fresh ? "timeout" : "no_sensors";
      if (!outcome.empty()) {
        publish(out, state);  // stop
        lock.unlock();
        result.success = outcome == "reached";
        result.outcome = outcome;
        if (outcome == "preempted")
          action_->setPreempted(result);
        else if (result.success)
          action_->setSucceeded(result);
        else
          action_->setAborted(result, outcome);
        return;
      }
      if (fresh && !map_.empty() &&
          !tb::planPath(inflated_, {pose->x, pose->y}, target, tb::PathCost{&clearance_, path_clearance_, 5.0})) {
        publish(out, state);  // unreachable (walled off or outside the map): stop and say so
        lock.unlock();
        ROS_WARN("dwa_arbiter: drive home: no path to (%.2f, %.2f)", target.x, target.y);
        result.success = false;
        result.outcome = "no_path";
        action_->setAborted(result, "no_path");
        return;
      }
      if (fresh) {
        std::string controller = "drive_home";
        out = dwaCommand(*pose, target, &controller, true, true);
        state.reason = controller;
      } else {
        state.reason = why;
      }
      last_scan = scan_ ? scan_->header.stamp : ros::Time();
      publish(out, state);
      if (!fresh) {
        // In lockstep every stop is answered at once: without a pause the wait would spend the home timeout
        // (sim time) in a moment of wall time, before the missing node is back.
        lock.unlock();
        ros::WallDuration(0.1).sleep();
        lock.lock();
      }
      tb_msgs::DriveHomeFeedback fb;
      fb.distance = remaining;
      fb.controller = state.reason;
      action_->publishFeedback(fb);
      // One command per scan: in lockstep the next scan is the simulator's answer; on a robot it comes at 5 Hz.
      answered = scan_cv_.wait_for(lock, std::chrono::milliseconds(500), [&] {
        return scan_ && scan_->header.stamp > last_scan;
      }) || !sync_to_clock_;
    }
  }

  ros::NodeHandle nh_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  std::unique_ptr<actionlib::SimpleActionServer<tb_msgs::DriveHomeAction>> action_;
  ros::Publisher cmd_pub_, state_pub_, candidates_pub_;
  ros::Subscriber map_sub_, scan_sub_, odom_sub_, goal_sub_, dqn_sub_, tf_sub_, tf_static_sub_;
  std::optional<tb::DwaPlanner> planner_;
  std::mutex mutex_;
  std::condition_variable scan_cv_;
  tb::Grid map_, inflated_;
  std::vector<float> clearance_;
  double path_clearance_ = 0.35;
  sensor_msgs::LaserScanConstPtr scan_;
  ros::Time used_scan_;  // stamp of the scan the last decision was made on
  nav_msgs::OdometryConstPtr odom_;
  ros::WallTime scan_wall_, odom_wall_, map_odom_wall_;  // when each last arrived
  bool map_odom_static_ = false;
  bool time_jumped_ = false;  // a scan went back in time since the drive home started
  double wall_timeout_ = 1.0, no_sensor_abort_ = 10.0;
  std::optional<tb::Point> goal_;
  std::optional<std::vector<tb::Point>> path_;
  tb::Point path_goal_;
  tb::StuckDetector stuck_;
  int replan_counter_ = 0;
  bool dwa_in_charge_ = false;
  std::atomic<bool> driving_home_{false};
  uint32_t takeovers_ = 0, dwa_steps_ = 0, dqn_steps_ = 0;
  double backup_speed_ = 0.05, backup_check_ = 0.4, rotate_threshold_ = 1.0;
  double rotate_sign_ = 0.0;  // the direction of the turn in progress (0: none)
  double takeover_, sensor_timeout_, lookahead_, inflation_, local_radius_, local_resolution_;
  double home_tolerance_, home_timeout_, stuck_time_, recovery_turn_;
  bool sync_to_clock_ = true;
  double sensor_x_ = -0.032;
  double recovery_time_ = 1.0, recovery_until_ = 0.0, recovery_w_ = 0.0;
  int occupied_threshold_;
  tb::UnknownPolicy unknown_;
  std::string map_frame_, odom_frame_, base_frame_;
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "dwa_arbiter");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<Arbiter> arbiter;
  try {
    arbiter = std::make_unique<Arbiter>(nh, pnh);
  } catch (const std::invalid_argument& e) {
    ROS_FATAL("dwa_arbiter: %s", e.what());
    return 2;
  }
  ros::AsyncSpinner spinner(4);  // the drive-home action blocks its thread while callbacks keep coming
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
