// The dwa_arbiter node's sensor side: the latest /scan and /odom, map -> odom's arrivals (tb_dwa_core's SensorLog
// keeps the times), and the lockstep wait for the scan a command answers. ROS-side: built into the node, never into
// tb_dwa_core. The node's mutex guards this and the node's decisions together, so a decision is made on exactly the
// scan it waited for; every method but the subscriptions' is called with it held.
#pragma once

#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2_msgs/TFMessage.h>

#include <condition_variable>
#include <mutex>
#include <optional>
#include <string>

#include "tb_dwa_assist/arbitration.hpp"
#include "tb_dwa_assist/sensor_log.hpp"

namespace tb_dwa_assist {

class SensorInputs {
 public:
  // Subscribes to odom, /tf and /tf_static (the scan comes through scan(): a restart concerns the node too).
  SensorInputs(ros::NodeHandle& nh, const ArbiterParams& params, std::mutex& mutex);

  // A /scan: kNew kept; kLate not kept (malformed, or out of order); kClockBack kept, from a restarted clock: the
  // caller starts over too. Each but kNew is logged.
  StampOrder scan(const sensor_msgs::LaserScanConstPtr& scan);

  // Up to 0.5 s (wall) for a scan stamped after `after`, with the odometry of its instant (in lockstep published just
  // before it, on its own connection: deciding without it would use the previous step's velocity).
  bool waitForScanAfter(std::unique_lock<std::mutex>& lock, const ros::Time& after);

  // What the core decides on: the latest scan, `pose` at its time, odometry's velocity, the controller's clock.
  ArbiterInput inputs(const std::optional<Pose2D>& pose, std::optional<std::string> why,
                      std::optional<Hold> hold) const;
  // Why the sensors (or the pose, with tf's `pose_why`) cannot be used now; nothing when they can.
  std::optional<std::string> stale(const std::optional<Pose2D>& pose, const std::string& pose_why) const;

  // The controller's time. In lockstep the latest scan's stamp: the clock stands at it while nodes think, but
  // /clock comes on its own connection and can lag a step behind, which would move stuck and recovery timers (and
  // the drive-home timeout) by a period from one run to the next. On a robot, the clock.
  ros::Time clockNow() const;
  ros::Time scanStamp() const { return scan_ ? scan_->header.stamp : ros::Time(); }

 private:
  void onOdom(const nav_msgs::OdometryConstPtr& odom);
  void noteMapToOdom(const tf2_msgs::TFMessage& m, bool is_static);

  const ArbiterParams& p_;
  std::mutex& mutex_;
  std::condition_variable arrived_;
  SensorLog log_;
  sensor_msgs::LaserScanConstPtr scan_;
  nav_msgs::OdometryConstPtr odom_;
  ros::Subscriber odom_sub_, tf_sub_, tf_static_sub_;
};

}  // namespace tb_dwa_assist
