// The dwa_arbiter node's tf side: the robot's pose in the map frame at a scan's time, and goals moved into the map
// frame. ROS-side: built into the node, never into tb_dwa_core.
#pragma once

#include <geometry_msgs/PoseStamped.h>
#include <ros/time.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <optional>
#include <string>

#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

struct Frames {
  std::string map, odom, base;
  double sensor_timeout = 0.5;  // s: a base pose older than this is not used
};

class TfPoses {
 public:
  explicit TfPoses(Frames frames) : frames_(std::move(frames)), listener_(buffer_) {}

  // The robot in the map frame at `at` (the scan's time): odom -> base at that time composed with the latest
  // map -> odom. SLAM's correction only changes at its updates (GMapping holds it between them), so waiting for a
  // map -> odom dated after the scan would only add latency. Without an odom frame, map -> base itself. Nothing
  // (with the reason in `why`) when tf cannot say or the pose is older than the sensor timeout.
  std::optional<Pose2D> robotPose(std::string* why, ros::Time at = ros::Time(0));

  // The goal in the map frame, at its stamp if tf has it soon, else at the latest; throws tf2::TransformException.
  geometry_msgs::PoseStamped inMap(const geometry_msgs::PoseStamped& goal);

 private:
  // Wall-time polling for up to 0.1 s: in lockstep sim time stands still, so tf's own timeout would never expire.
  bool canTransformSoon(const std::string& target, const std::string& source, const ros::Time& at);
  // base in `frame` at `at` if it comes soon, else the latest; nothing if that is older than sensor_timeout.
  std::optional<Pose2D> freshPose(const std::string& frame, ros::Time at, std::string* why);

  Frames frames_;
  tf2_ros::Buffer buffer_;
  tf2_ros::TransformListener listener_;
};

}  // namespace tb_dwa_assist
