#include "tb_dwa_assist/sensor_inputs.hpp"

#include <chrono>
#include <cmath>

#include "tb_dwa_assist/ros_conversions.hpp"

namespace tb_dwa_assist {

namespace {
double wallNow() { return ros::WallTime::now().toSec(); }
}  // namespace

SensorInputs::SensorInputs(ros::NodeHandle& nh, const ArbiterParams& params, std::mutex& mutex)
    : p_(params), mutex_(mutex), log_(!params.sync_to_clock, params.sensor_timeout) {
  odom_sub_ = nh.subscribe("odom", 20, &SensorInputs::onOdom, this, ros::TransportHints().tcpNoDelay());
  // Only to know when map -> odom last arrived (tf2's buffer keeps stamps, not arrival times).
  tf_sub_ = nh.subscribe<tf2_msgs::TFMessage>("/tf", 100, [this](const auto& m) { noteMapToOdom(*m, false); });
  tf_static_sub_ =
      nh.subscribe<tf2_msgs::TFMessage>("/tf_static", 10, [this](const auto& m) { noteMapToOdom(*m, true); });
}

StampOrder SensorInputs::scan(const sensor_msgs::LaserScanConstPtr& s) {
  if (!(s->angle_increment != 0.0) || !std::isfinite(s->angle_increment) || s->ranges.empty()) {
    ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /scan with angle_increment %g and %zu ranges ignored", s->angle_increment,
                      s->ranges.size());
    return StampOrder::kLate;
  }
  const SensorLog::ScanArrival a = log_.scan(s->header.stamp.toNSec(), ros::Time::now().toNSec(), wallNow());
  if (a.order == StampOrder::kLate) {
    ROS_WARN_THROTTLE(5.0, "dwa_arbiter: /scan at %.3f is older than the last one (%.3f): out of order, dropped",
                      s->header.stamp.toSec(), scan_->header.stamp.toSec());
    return a.order;
  }
  if (a.order == StampOrder::kClockBack)
    ROS_WARN("dwa_arbiter: /scan went back in time by %.3f s (simulator restarted?): starting over",
             (scan_->header.stamp - s->header.stamp).toSec());
  if (a.drop_odom) odom_.reset();  // from the old clock
  if (a.warning) ROS_WARN("dwa_arbiter: %s", a.warning->c_str());
  scan_ = s;
  arrived_.notify_all();
  return a.order;
}

void SensorInputs::onOdom(const nav_msgs::OdometryConstPtr& o) {
  if (!std::isfinite(o->twist.twist.linear.x) || !std::isfinite(o->twist.twist.angular.z)) return;
  std::lock_guard<std::mutex> lock(mutex_);
  odom_ = o;
  log_.odom(o->header.stamp.toNSec(), wallNow());
  arrived_.notify_all();
}

void SensorInputs::noteMapToOdom(const tf2_msgs::TFMessage& m, bool is_static) {
  for (const auto& t : m.transforms) {
    if (t.child_frame_id != p_.odom_frame || t.header.frame_id != p_.map_frame) continue;
    std::lock_guard<std::mutex> lock(mutex_);
    log_.mapToOdom(is_static, wallNow());
  }
}

bool SensorInputs::waitForScanAfter(std::unique_lock<std::mutex>& lock, const ros::Time& after) {
  return arrived_.wait_for(lock, std::chrono::milliseconds(500),
                           [&] { return scan_ && scan_->header.stamp > after && log_.odomOfScan(); });
}

ArbiterInput SensorInputs::inputs(const std::optional<Pose2D>& pose, std::optional<std::string> why,
                                  std::optional<Hold> hold) const {
  const Velocity current = odom_ ? Velocity{odom_->twist.twist.linear.x, odom_->twist.twist.angular.z} : Velocity{};
  return {scan_ ? scanView(*scan_) : ScanView{}, pose, current, clockNow().toSec(), std::move(why), std::move(hold)};
}

std::optional<std::string> SensorInputs::stale(const std::optional<Pose2D>& pose, const std::string& pose_why) const {
  if (std::optional<std::string> reason = log_.stale(ros::Time::now().toNSec(), wallNow(), p_)) return reason;
  if (!pose) return pose_why;
  return std::nullopt;
}

ros::Time SensorInputs::clockNow() const { return p_.sync_to_clock && scan_ ? scan_->header.stamp : ros::Time::now(); }

}  // namespace tb_dwa_assist
