#include "tb_dwa_assist/tf_poses.hpp"

#include <ros/ros.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>

#include "tb_dwa_assist/ros_conversions.hpp"

namespace tb_dwa_assist {

bool TfPoses::canTransformSoon(const std::string& target, const std::string& source, const ros::Time& at) {
  for (int i = 0; i < 20 && !buffer_.canTransform(target, source, at); ++i) ros::WallDuration(0.005).sleep();
  return buffer_.canTransform(target, source, at);
}

std::optional<Pose2D> TfPoses::robotPose(std::string* why, ros::Time at) {
  const bool odom = buffer_._frameExists(frames_.odom);
  const std::optional<Pose2D> base = freshPose(odom ? frames_.odom : frames_.map, at, why);
  if (!base || !odom) return base;
  try {
    return compose(poseOf(buffer_.lookupTransform(frames_.map, frames_.odom, ros::Time(0)).transform), *base);
  } catch (const tf2::TransformException& e) {
    *why = std::string("tf: ") + e.what();
    return std::nullopt;
  }
}

std::optional<Pose2D> TfPoses::freshPose(const std::string& frame, ros::Time at, std::string* why) {
  try {
    if (!at.isZero() && !canTransformSoon(frame, frames_.base, at)) at = ros::Time(0);
    const auto t = buffer_.lookupTransform(frame, frames_.base, at);
    if ((ros::Time::now() - t.header.stamp).toSec() > frames_.sensor_timeout && !t.header.stamp.isZero()) {
      *why = "tf " + frame + " -> " + frames_.base + " older than " + std::to_string(frames_.sensor_timeout) + " s";
      return std::nullopt;
    }
    return poseOf(t.transform);
  } catch (const tf2::TransformException& e) {
    *why = std::string("tf: ") + e.what();
    return std::nullopt;
  }
}

geometry_msgs::PoseStamped TfPoses::inMap(const geometry_msgs::PoseStamped& goal) {
  geometry_msgs::PoseStamped at_latest = goal;
  if (!canTransformSoon(frames_.map, goal.header.frame_id, goal.header.stamp)) at_latest.header.stamp = ros::Time(0);
  return buffer_.transform(at_latest, frames_.map);
}

}  // namespace tb_dwa_assist
