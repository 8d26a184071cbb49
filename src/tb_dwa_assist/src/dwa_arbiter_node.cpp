// dwa_arbiter: passes the DQN's command through, or the DWA's when the closest obstacle is within the takeover
// distance (paper §3.4, Fig. 3b); drives the robot home between episodes. Here: topics, the lockstep wait, tf and
// the action; messages and parameters are translated in ros_conversions, and the policy is the tb_dwa_core library.
#include <actionlib/server/simple_action_server.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tb_msgs/ArbiterState.h>
#include <tb_msgs/DriveHomeAction.h>
#include <tf2_msgs/TFMessage.h>

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>

#include "tb_dwa_assist/arbitration.hpp"
#include "tb_dwa_assist/freshness.hpp"
#include "tb_dwa_assist/params.hpp"
#include "tb_dwa_assist/ros_conversions.hpp"
#include "tb_dwa_assist/stamps.hpp"
#include "tb_dwa_assist/tf_poses.hpp"

namespace tb = tb_dwa_assist;

class Arbiter {
 public:
  Arbiter(ros::NodeHandle& nh, const tb::ArbiterParams& params)
      : nh_(nh),
        p_(params),
        poses_({params.map_frame, params.odom_frame, params.base_frame, params.sensor_timeout}),
        core_(params) {
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
    state_pub_ = nh.advertise<tb_msgs::ArbiterState>("dwa/state", 20);
    candidates_pub_ = nh.advertise<tb_msgs::DwaCandidates>("dwa/candidates", 5);
    diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
    ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    map_sub_ = nh.subscribe("map", 1, &Arbiter::onMap, this);
    scan_sub_ = nh.subscribe("scan", 5, &Arbiter::onScan, this, fast);
    odom_sub_ = nh.subscribe("odom", 20, &Arbiter::onOdom, this, fast);
    goal_sub_ = nh.subscribe("goal", 5, &Arbiter::onGoal, this);
    dqn_sub_ = nh.subscribe("dql/cmd_vel", 20, &Arbiter::onDqn, this, fast);
    // A person ahead of every controller (hold.hpp): teleop on its own topic, so it never fights the arbiter on
    // /cmd_vel (turtlebot3_teleop_key cmd_vel:=teleop/cmd_vel).
    estop_sub_ = nh.subscribe("e_stop", 5, &Arbiter::onEstop, this);
    teleop_sub_ = nh.subscribe("teleop/cmd_vel", 5, &Arbiter::onTeleop, this, fast);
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
      tb::Grid grid = tb::gridOf(*m, p_);
      std::lock_guard<std::mutex> lock(mutex_);
      core_.setMap(std::move(grid));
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
      const auto last = scan_ ? std::optional<std::int64_t>(scan_->header.stamp.toNSec()) : std::nullopt;
      const tb::StampOrder order = tb::stampOrder(s->header.stamp.toNSec(), last, ros::Time::now().toNSec());
      if (order == tb::StampOrder::kLate) {
        ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /scan at %.3f is older than the last one (%.3f): out of order, dropped",
                          s->header.stamp.toSec(), scan_->header.stamp.toSec());
        return;
      }
      jumped = order == tb::StampOrder::kClockBack;
      if (jumped) {
        // A restarted simulator starts its clock again: what was learnt about the old timeline means nothing now.
        ROS_WARN("dwa_arbiter: /scan went back in time by %.3f s (simulator restarted?): starting over",
                 (scan_->header.stamp - s->header.stamp).toSec());
        used_scan_ = ros::Time();
        if (odom_ && odom_->header.stamp > s->header.stamp) odom_.reset();  // from the old clock
        core_.restart();
        skew_.reset();
        time_jumped_ = true;
      }
      scan_ = s;
      scan_wall_ = ros::WallTime::now();
      // With a simulator's clock, now() is 0 until the first /clock: no age to measure yet.
      const ros::Time now = ros::Time::now();
      if (!p_.sync_to_clock && !now.isZero()) noteSkew((now - s->header.stamp).toSec());
      scan_cv_.notify_all();
    }
    if (jumped) {
      // actionlib drops goals stamped before its current one as already preempted: on the new clock every goal
      // would be. A fresh server forgets the old timeline (a drive home in progress ends with "time_jump" first).
      action_->shutdown();
      startActionServer();
    }
  }

  // On a robot the stamps come from its clock: a disagreement with this one makes every age below wrong. Warned
  // about at once and then every 30 s of wall time (ROS_WARN_THROTTLE counts from time 0, 30 s into a run).
  void noteSkew(double age) {
    skew_.add(age);
    const std::optional<double> skew = skew_.estimate();
    const ros::WallTime wall = ros::WallTime::now();
    if (!skew || std::abs(*skew) <= tb::kSkewWarning || std::abs(*skew) > p_.sensor_timeout) return;
    if (!skew_warned_.isZero() && (wall - skew_warned_).toSec() < 30.0) return;
    skew_warned_ = wall;
    ROS_WARN(
        "dwa_arbiter: this computer's clock is %.2f s %s the /scan stamps: synchronise the clocks (chrony; "
        "chronyc tracking)",
        std::abs(*skew), *skew > 0 ? "ahead of" : "behind");
  }

  void startActionServer() {
    action_ = std::make_unique<actionlib::SimpleActionServer<tb_msgs::DriveHomeAction>>(
        nh_, "drive_home", [this](const tb_msgs::DriveHomeGoalConstPtr& g) { driveHome(g); }, false);
    action_->start();
  }

  void onEstop(const std_msgs::Bool& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (m.data == estop_) return;
    estop_ = m.data;
    ROS_WARN("dwa_arbiter: e-stop %s", estop_ ? "pressed: holding the robot still" : "released");
    if (estop_) cmd_pub_.publish(geometry_msgs::Twist());  // at once, not at the next command
  }

  void onTeleop(const geometry_msgs::Twist& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!teleop_)
      ROS_INFO("dwa_arbiter: teleop drives; the episode is held (%.1f s after its last command)", p_.teleop_timeout);
    teleop_ = tb::Velocity{t.linear.x, t.angular.z};
    teleop_wall_ = ros::WallTime::now();
    // On a robot at once; in lockstep every /cmd_vel steps the simulator, so only in answer to the DQN's commands.
    if (!p_.sync_to_clock && !estop_) cmd_pub_.publish(tb::twist(tb::holdOf(overrides(), p_.teleop_timeout)->cmd));
  }

  void onTf(const tf2_msgs::TFMessageConstPtr& m) { noteMapToOdom(*m, false); }
  void onTfStatic(const tf2_msgs::TFMessageConstPtr& m) { noteMapToOdom(*m, true); }

  void noteMapToOdom(const tf2_msgs::TFMessage& m, bool is_static) {
    for (const auto& t : m.transforms) {
      if (t.child_frame_id != p_.odom_frame || t.header.frame_id != p_.map_frame) continue;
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
      in_map = poses_.inMap(*g);
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /goal in '%s' not usable in '%s': %s", g->header.frame_id.c_str(),
                        p_.map_frame.c_str(), e.what());
      return;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    core_.setGoal({in_map.pose.position.x, in_map.pose.position.y});
  }

  void onDqn(const geometry_msgs::Twist& dqn) {
    if (driving_home_) return;  // the DQN is not in charge while driving home
    bool answered = true;
    if (p_.sync_to_clock) {
      // Lockstep: each command answers one new scan. Decide on that scan (and the odometry of the same instant),
      // never on the one the previous decision used: topics arrive on separate connections, in any order. None
      // within the wait means the simulator is not stepping (its /clock stops with it, so sim-time ages cannot say).
      std::unique_lock<std::mutex> lock(mutex_);
      answered = waitForScanAfter(lock, used_scan_);
    }
    std::string why;
    const std::optional<tb::Pose2D> pose = poses_.robotPose(&why, scanStamp());
    std::lock_guard<std::mutex> lock(mutex_);
    if (driving_home_) return;  // drive-home started while this command waited
    if (scan_) used_scan_ = scan_->header.stamp;
    const tb::ArbiterInput in =
        inputs(pose, answered ? stale(pose, why) : "no new /scan and /odom within 0.5 s (wall) of the command");
    const tb::Decision d = core_.decide(in, {dqn.linear.x, dqn.angular.z});
    if (d.controller == tb::Controller::kStop) ROS_ERROR_THROTTLE(2.0, "dwa_arbiter: stopping: %s", d.reason.c_str());
    tb_msgs::ArbiterState state;
    state.dqn_cmd = dqn;
    state.header.stamp = used_scan_;  // the scan this decision answers: the agent pairs them by stamp
    publish(d, state, pose);
  }

  // --- helpers: called with mutex_ held, except scanStamp(), which must be called without it ----------------------
  tb::ScanView scanView() const { return scan_ ? tb::scanView(*scan_) : tb::ScanView{}; }

  // What the core decides on: the latest scan, `pose` at its time, odometry's velocity and the controller's clock.
  tb::ArbiterInput inputs(const std::optional<tb::Pose2D>& pose, std::optional<std::string> why) const {
    const tb::Velocity current =
        odom_ ? tb::Velocity{odom_->twist.twist.linear.x, odom_->twist.twist.angular.z} : tb::Velocity{};
    return {scanView(), pose, current, clockNow().toSec(), std::move(why), tb::holdOf(overrides(), p_.teleop_timeout)};
  }

  tb::Overrides overrides() const {
    return {estop_, teleop_, teleop_ ? (ros::WallTime::now() - teleop_wall_).toSec() : 0.0};
  }

  // Why the sensors (or the pose, with tf's `pose_why`) cannot be used now; nothing when they can.
  std::optional<std::string> stale(const std::optional<tb::Pose2D>& pose, const std::string& pose_why) const {
    const ros::Time now = ros::Time::now();
    // With use_sim_time, now() is 0 until the first /clock: every stamp would look young.
    if (now.isZero()) return std::string("no /clock yet (use_sim_time is set)");
    const ros::WallTime wall = ros::WallTime::now();
    tb::SensorAges ages;
    if (scan_) ages.scan = (now - scan_->header.stamp).toSec(), ages.scan_wall = (wall - scan_wall_).toSec();
    if (odom_) ages.odom = (now - odom_->header.stamp).toSec(), ages.odom_wall = (wall - odom_wall_).toSec();
    if (!map_odom_wall_.isZero()) ages.map_odom_wall = (wall - map_odom_wall_).toSec();
    ages.map_odom_static = map_odom_static_;
    if (!p_.sync_to_clock) ages.skew = skew_.estimate(), ages.skew_pending = !ages.skew;
    if (std::optional<std::string> reason = tb::staleReason(ages, p_)) return reason;
    if (!pose) return pose_why;
    return std::nullopt;
  }

  // The controller's time. In lockstep the latest scan's stamp: the clock stands at it while nodes think, but
  // /clock comes on its own connection and can lag a step behind, which would move stuck and recovery timers (and
  // the drive-home timeout) by a period from one run to the next. On a robot, the clock. Called with mutex_ held.
  ros::Time clockNow() const { return p_.sync_to_clock && scan_ ? scan_->header.stamp : ros::Time::now(); }

  // The odometry of the latest scan's instant has come (in lockstep it is published just before the scan, on its
  // own connection: deciding without it would use the previous step's velocity).
  bool odomOfScan() const { return odom_ && odom_->header.stamp >= scan_->header.stamp; }

  // Up to 0.5 s (wall) for a scan stamped after `after`, with its odometry.
  bool waitForScanAfter(std::unique_lock<std::mutex>& lock, const ros::Time& after) {
    return scan_cv_.wait_for(lock, std::chrono::milliseconds(500),
                             [&] { return scan_ && scan_->header.stamp > after && odomOfScan(); });
  }

  ros::Time scanStamp() {
    std::lock_guard<std::mutex> lock(mutex_);
    return scan_ ? scan_->header.stamp : ros::Time(0);
  }

  // The decision as /cmd_vel and dwa/state, and for views (live_view, bags) every arc the DWA scored with its
  // terms, as Nav2's DWB publishes critic scores.
  void publish(const tb::Decision& d, tb_msgs::ArbiterState& state, const std::optional<tb::Pose2D>& pose = {}) {
    if (d.assist && d.assist->no_path)
      ROS_WARN_THROTTLE(5.0, "dwa_arbiter: no path to (%.2f, %.2f); steering straight", d.assist->steered.x,
                        d.assist->steered.y);
    if (d.assist && d.assist->plan && pose && candidates_pub_.getNumSubscribers() > 0) {
      tb_msgs::DwaCandidates msg = tb::candidatesMessage(*pose, d.assist->steered, *d.assist->plan, p_.dwa.horizon);
      msg.header.stamp = scan_ ? scan_->header.stamp : ros::Time::now();
      msg.header.frame_id = p_.map_frame;
      candidates_pub_.publish(msg);
    }
    if (state.header.stamp.isZero()) state.header.stamp = scan_ ? scan_->header.stamp : ros::Time::now();
    state.controller = tb::controllerConstant(d.controller);
    state.reason = d.reason;
    state.closest_obstacle = d.closest;
    state.cmd = tb::twist(d.cmd);
    state.takeovers = core_.takeover().takeovers();
    state.dwa_steps = core_.dwaSteps();
    state.dqn_steps = core_.dqnSteps();
    cmd_pub_.publish(state.cmd);
    state_pub_.publish(state);
    diagnose(d);
  }

  // /diagnostics on each change of level or message, and once a second (wall) otherwise.
  void diagnose(const tb::Decision& d) {
    diagnostic_msgs::DiagnosticArray array;
    array.status.push_back(tb::diagnosticStatus(d, core_));
    const auto& st = array.status.back();
    const ros::WallTime wall = ros::WallTime::now();
    if (st.level == diag_level_ && st.message == diag_message_ && (wall - diag_wall_).toSec() < 1.0) return;
    diag_level_ = st.level, diag_message_ = st.message, diag_wall_ = wall;
    array.header.stamp = ros::Time::now();
    diagnostics_pub_.publish(array);
  }

  // --- drive home ------------------------------------------------------------------------------------------------
  void driveHome(const tb_msgs::DriveHomeGoalConstPtr& goal) {
    const tb::Point target{goal->target.x, goal->target.y};
    driving_home_ = true;
    struct Done {
      std::atomic<bool>& flag;
      ~Done() { flag = false; }
    } done{driving_home_};
    std::unique_lock<std::mutex> lock(mutex_);
    const ros::Time start = clockNow();
    tb::DriveHome home = core_.startDriveHome(target, goal->tolerance, goal->timeout);
    time_jumped_ = false;
    // Decide on a scan taken after the goal arrived: the last one may predate a teleport or the DQN's last step (the
    // pose at its stamp would say "home" when the robot is elsewhere). In lockstep a stop command is what makes the
    // simulator publish the next one.
    tb_msgs::ArbiterState state;
    tb::Decision waiting{tb::Controller::kDriveHome, "waiting for a scan after the goal", {}, 0.0, std::nullopt};
    const ros::Time before = scan_ ? scan_->header.stamp : ros::Time();
    publish(waiting, state);
    // lockstep: the last command was answered by a scan (the simulator is stepping)
    bool answered = waitForScanAfter(lock, before) || !p_.sync_to_clock;
    lock.unlock();
    const ros::WallTime wall_start = ros::WallTime::now();
    double held = 0.0, held_wall = 0.0;  // s: a person held the robot (sim, wall): not the drive's time
    ros::Time last_clock = clockNow();
    ros::WallTime last_wall = wall_start;
    tb_msgs::DriveHomeResult result;
    bool started = false;             // result.start holds the first pose known
    std::string controller = "none";  // what drove the last command
    while (ros::ok()) {
      std::string why;
      const std::optional<tb::Pose2D> pose = poses_.robotPose(&why, scanStamp());
      lock.lock();
      if (scan_) used_scan_ = scan_->header.stamp;
      const tb::ArbiterInput in =
          inputs(pose, answered ? stale(pose, why) : "no new /scan within 0.5 s (wall) of the last command");
      const ros::Time clock = clockNow();
      const ros::WallTime wall = ros::WallTime::now();
      if (in.hold) held += (clock - last_clock).toSec(), held_wall += (wall - last_wall).toSec();
      last_clock = clock, last_wall = wall;
      const tb::DriveHomeDecision d =
          core_.driveHomeStep(home,
                              {pose, !in.stale, action_->isPreemptRequested(), time_jumped_,
                               (clock - start).toSec() - held, (wall - wall_start).toSec() - held_wall},
                              in);
      result.distance = home.status().remaining;
      if (pose && !started) {
        result.start = tb::pose2D(*pose);
        started = true;
      }
      state = tb_msgs::ArbiterState();
      const ros::Time last_scan = scan_ ? scan_->header.stamp : ros::Time();
      publish(d.decision, state, pose);  // a stop once the drive ends
      if (d.outcome != tb::DriveHomeOutcome::kContinue) {
        lock.unlock();
        finish(d.outcome, target, controller, result);
        return;
      }
      controller = d.decision.reason;
      if (in.stale || in.hold) {
        // In lockstep every stop is answered at once: without a pause the wait would spend the home timeout
        // (sim time) in a moment of wall time, before the missing node is back.
        lock.unlock();
        ros::WallDuration(0.1).sleep();
        lock.lock();
      }
      tb_msgs::DriveHomeFeedback fb;
      fb.distance = home.status().remaining;
      fb.controller = controller;
      action_->publishFeedback(fb);
      // One command per scan: in lockstep the next scan is the simulator's answer; on a robot it comes at 5 Hz.
      answered = waitForScanAfter(lock, last_scan) || !p_.sync_to_clock;
      lock.unlock();
    }
  }

  void finish(tb::DriveHomeOutcome outcome, const tb::Point& target, const std::string& controller,
              tb_msgs::DriveHomeResult& result) {
    result.success = outcome == tb::DriveHomeOutcome::kReached;
    result.outcome = tb::outcomeConstant(outcome);
    result.controller = controller;
    if (outcome == tb::DriveHomeOutcome::kPreempted) return action_->setPreempted(result);
    if (result.success) return action_->setSucceeded(result);
    ROS_WARN("dwa_arbiter: drive home to (%.2f, %.2f) failed (%s) from (%.2f, %.2f, %.2f rad), %.2f m left, %s",
             target.x, target.y, result.outcome.c_str(), result.start.x, result.start.y, result.start.theta,
             result.distance, controller.c_str());
    action_->setAborted(result, result.outcome);
  }

  ros::NodeHandle nh_;
  const tb::ArbiterParams p_;
  tb::TfPoses poses_;
  std::unique_ptr<actionlib::SimpleActionServer<tb_msgs::DriveHomeAction>> action_;
  ros::Publisher cmd_pub_, state_pub_, candidates_pub_, diagnostics_pub_;
  ros::Subscriber map_sub_, scan_sub_, odom_sub_, goal_sub_, dqn_sub_, tf_sub_, tf_static_sub_, estop_sub_, teleop_sub_;
  tb::Arbitration core_;
  tb::ClockSkew skew_;
  ros::WallTime skew_warned_;
  std::mutex mutex_;
  std::condition_variable scan_cv_;
  sensor_msgs::LaserScanConstPtr scan_;
  ros::Time used_scan_;  // stamp of the scan the last decision was made on
  nav_msgs::OdometryConstPtr odom_;
  ros::WallTime scan_wall_, odom_wall_, map_odom_wall_;  // when each last arrived
  bool map_odom_static_ = false;
  bool time_jumped_ = false;  // a scan went back in time since the drive home started
  bool estop_ = false;
  std::optional<tb::Velocity> teleop_;  // the latest teleop command, and when it arrived
  ros::WallTime teleop_wall_;
  std::uint8_t diag_level_ = 255;  // the last /diagnostics status sent, and when
  std::string diag_message_;
  ros::WallTime diag_wall_;
  std::atomic<bool> driving_home_{false};
};

int main(int argc, char** argv) {
  ros::init(argc, argv, "dwa_arbiter");
  ros::NodeHandle nh, pnh("~");
  std::unique_ptr<Arbiter> arbiter;
  try {
    arbiter = std::make_unique<Arbiter>(nh, tb::loadParams(pnh));
  } catch (const std::invalid_argument& e) {
    ROS_FATAL("dwa_arbiter: %s", e.what());
    return 2;
  }
  ros::AsyncSpinner spinner(4);  // the drive-home action blocks its thread while callbacks keep coming
  spinner.start();
  ros::waitForShutdown();
  return 0;
}
