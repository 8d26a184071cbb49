// dwa_arbiter: passes the DQN's command through, or the DWA's when the closest obstacle is within the takeover
// distance (paper §3.4, Fig. 3b); drives the robot home between episodes. Here: topics, tf and the action; the sensors
// and the lockstep wait are sensor_inputs, what a decision publishes is decision_outputs, messages and parameters are
// translated in ros_conversions, and the policy is the tb_dwa_core library.
#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <std_msgs/Bool.h>
#include <tb_msgs/ArbiterState.h>
#include <tb_msgs/DriveHomeAction.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>

#include "tb_dwa_assist/arbitration.hpp"
#include "tb_dwa_assist/decision_outputs.hpp"
#include "tb_dwa_assist/params.hpp"
#include "tb_dwa_assist/ros_conversions.hpp"
#include "tb_dwa_assist/sensor_inputs.hpp"
#include "tb_dwa_assist/tf_poses.hpp"

namespace tb = tb_dwa_assist;

class Arbiter {
 public:
  Arbiter(ros::NodeHandle& nh, const tb::ArbiterParams& params)
      : nh_(nh),
        p_(params),
        poses_({params.map_frame, params.odom_frame, params.base_frame, params.sensor_timeout}),
        core_(params),
        sensors_(nh, p_, mutex_),
        out_(nh, p_) {
    ros::TransportHints fast = ros::TransportHints().tcpNoDelay();
    map_sub_ = nh.subscribe("map", 1, &Arbiter::onMap, this);
    scan_sub_ = nh.subscribe("scan", 5, &Arbiter::onScan, this, fast);
    goal_sub_ = nh.subscribe("goal", 5, &Arbiter::onGoal, this);
    dqn_sub_ = nh.subscribe("dql/cmd_vel", 20, &Arbiter::onDqn, this, fast);
    // A person ahead of every controller (hold.hpp): teleop on its own topic, so it never fights the arbiter on
    // /cmd_vel (turtlebot3_teleop_key cmd_vel:=teleop/cmd_vel).
    estop_sub_ = nh.subscribe("e_stop", 5, &Arbiter::onEstop, this);
    teleop_sub_ = nh.subscribe("teleop/cmd_vel", 5, &Arbiter::onTeleop, this, fast);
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
    std::unique_lock<std::mutex> lock(mutex_);
    if (sensors_.scan(s) != tb::StampOrder::kClockBack) return;
    // A restarted simulator starts its clock again: what was learnt about the old timeline means nothing now.
    used_scan_ = ros::Time();
    core_.restart();
    time_jumped_ = true;
    lock.unlock();
    // actionlib drops goals stamped before its current one as already preempted: on the new clock every goal would
    // be. A fresh server forgets the old timeline (a drive home in progress ends with "time_jump" first).
    action_->shutdown();
    startActionServer();
  }

  void startActionServer() {
    action_ = std::make_unique<actionlib::SimpleActionServer<tb_msgs::DriveHomeAction>>(
        nh_, "drive_home", [this](const tb_msgs::DriveHomeGoalConstPtr& g) { driveHome(g); }, false);
    action_->start();
  }

  void onEstop(const std_msgs::Bool& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!person_.estop(m.data)) return;
    ROS_WARN("dwa_arbiter: e-stop %s", m.data ? "pressed: holding the robot still" : "released");
    if (m.data) out_.command(geometry_msgs::Twist());  // at once, not at the next command
  }

  void onTeleop(const geometry_msgs::Twist& t) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (person_.teleop({t.linear.x, t.angular.z}, wallNow()))
      ROS_INFO("dwa_arbiter: teleop drives; the episode is held (%.1f s after its last command)", p_.teleop_timeout);
    // On a robot at once; in lockstep every /cmd_vel steps the simulator, so only in answer to the DQN's commands.
    if (!p_.sync_to_clock && !person_.estopped())
      out_.command(tb::twist(tb::holdOf(person_.at(wallNow()), p_.teleop_timeout)->cmd));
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
      answered = sensors_.waitForScanAfter(lock, used_scan_);
    }
    std::string why;
    const std::optional<tb::Pose2D> pose = poseAtScan(&why);
    std::lock_guard<std::mutex> lock(mutex_);
    if (driving_home_) return;  // drive-home started while this command waited
    used_scan_ = sensors_.scanStamp();
    const tb::ArbiterInput in =
        inputs(pose, why, answered, "no new /scan and /odom within 0.5 s (wall) of the command");
    const tb::Decision d = core_.decide(in, {dqn.linear.x, dqn.angular.z});
    if (d.controller == tb::Controller::kStop) ROS_ERROR_THROTTLE(2.0, "dwa_arbiter: stopping: %s", d.reason.c_str());
    tb_msgs::ArbiterState state;
    state.dqn_cmd = dqn;
    state.header.stamp = used_scan_;  // the scan this decision answers: the agent pairs them by stamp
    publish(d, state, pose);
  }

  // --- helpers: called with mutex_ held, except poseAtScan() --------------------------------------------------
  tb::ArbiterInput inputs(const std::optional<tb::Pose2D>& pose, const std::string& why, bool answered,
                          const char* unanswered) const {
    return sensors_.inputs(pose, answered ? sensors_.stale(pose, why) : unanswered,
                           tb::holdOf(person_.at(wallNow()), p_.teleop_timeout));
  }
  static double wallNow() { return ros::WallTime::now().toSec(); }

  // The robot's pose at the latest scan's time (tf waits without the mutex: the scan's node may need it meanwhile).
  std::optional<tb::Pose2D> poseAtScan(std::string* why) {
    ros::Time at;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      at = sensors_.scanStamp();
    }
    return poses_.robotPose(why, at);
  }

  void publish(const tb::Decision& d, tb_msgs::ArbiterState& state, const std::optional<tb::Pose2D>& pose = {}) {
    const ros::Time scan = sensors_.scanStamp();
    out_.publish(d, state, pose, core_, scan.isZero() ? ros::Time::now() : scan, wallNow());
  }

  // --- drive home ------------------------------------------------------------------------------------------------
  void driveHome(const tb_msgs::DriveHomeGoalConstPtr& goal) {
    driving_home_ = true;
    struct Done {
      std::atomic<bool>& flag;
      ~Done() { flag = false; }
    } done{driving_home_};
    std::unique_lock<std::mutex> lock(mutex_);
    const ros::Time start = sensors_.clockNow();
    tb::DriveHome home = core_.startDriveHome({goal->target.x, goal->target.y}, goal->tolerance, goal->timeout);
    time_jumped_ = false;
    // Decide on a scan taken after the goal arrived: the last one may predate a teleport or the DQN's last step (the
    // pose at its stamp would say "home" when the robot is elsewhere). In lockstep a stop command is what makes the
    // simulator publish the next one.
    tb_msgs::ArbiterState state;
    const ros::Time before = sensors_.scanStamp();
    publish({tb::Controller::kDriveHome, "waiting for a scan after the goal", {}, 0.0, std::nullopt}, state);
    // lockstep: the last command was answered by a scan (the simulator is stepping)
    bool answered = sensors_.waitForScanAfter(lock, before) || !p_.sync_to_clock;
    lock.unlock();
    tb::DriveClock drive_clock(start.toSec(), wallNow());
    while (ros::ok()) {
      std::string why;
      const std::optional<tb::Pose2D> pose = poseAtScan(&why);
      lock.lock();
      used_scan_ = sensors_.scanStamp();
      const tb::ArbiterInput in = inputs(pose, why, answered, "no new /scan within 0.5 s (wall) of the last command");
      const tb::DriveClock::Elapsed t = drive_clock.step(in.now, wallNow(), in.hold.has_value());
      const tb::DriveHomeDecision d =
          core_.driveHomeStep(home, {pose, !in.stale, action_->isPreemptRequested(), time_jumped_, t.sim, t.wall}, in);
      state = tb_msgs::ArbiterState();
      publish(d.decision, state, pose);  // a stop once the drive ends
      if (d.outcome != tb::DriveHomeOutcome::kContinue) {
        const tb_msgs::DriveHomeResult result = tb::driveHomeResult(d.outcome, home, used_scan_);
        lock.unlock();
        if (d.outcome == tb::DriveHomeOutcome::kPreempted) return action_->setPreempted(result);
        if (result.success) return action_->setSucceeded(result);
        ROS_WARN("dwa_arbiter: %s", home.failureText(d.outcome).c_str());
        return action_->setAborted(result, result.outcome);
      }
      if (in.stale || in.hold) {
        // In lockstep every stop is answered at once: without a pause the wait would spend the home timeout
        // (sim time) in a moment of wall time, before the missing node is back.
        lock.unlock();
        ros::WallDuration(0.1).sleep();
        lock.lock();
      }
      action_->publishFeedback(tb::driveHomeFeedback(home));
      // One command per scan: in lockstep the next scan is the simulator's answer; on a robot it comes at 5 Hz.
      answered = sensors_.waitForScanAfter(lock, used_scan_) || !p_.sync_to_clock;
      lock.unlock();
    }
  }

  ros::NodeHandle nh_;
  const tb::ArbiterParams p_;
  tb::TfPoses poses_;
  std::unique_ptr<actionlib::SimpleActionServer<tb_msgs::DriveHomeAction>> action_;
  ros::Subscriber map_sub_, scan_sub_, goal_sub_, dqn_sub_, estop_sub_, teleop_sub_;
  std::mutex mutex_;  // guards everything below but driving_home_
  tb::Arbitration core_;
  tb::SensorInputs sensors_;
  tb::DecisionOutputs out_;
  tb::PersonInputs person_;   // e_stop and teleop
  ros::Time used_scan_;       // stamp of the scan the last decision was made on
  bool time_jumped_ = false;  // a scan went back in time since the drive home started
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
