#include "tb_dwa_assist/decision_outputs.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <tb_msgs/DwaCandidates.h>

#include "tb_dwa_assist/ros_conversions.hpp"

namespace tb_dwa_assist {

DecisionOutputs::DecisionOutputs(ros::NodeHandle& nh, const ArbiterParams& params) : p_(params) {
  cmd_pub_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 5);
  state_pub_ = nh.advertise<tb_msgs::ArbiterState>("dwa/state", 20);
  candidates_pub_ = nh.advertise<tb_msgs::DwaCandidates>("dwa/candidates", 5);
  diagnostics_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("/diagnostics", 5);
}

void DecisionOutputs::publish(const Decision& d, tb_msgs::ArbiterState& state, const std::optional<Pose2D>& pose,
                              const Arbitration& core, const ros::Time& stamp, double wall) {
  if (d.assist && d.assist->no_path)
    ROS_WARN_THROTTLE(5.0, "dwa_arbiter: no path to (%.2f, %.2f); steering straight", d.assist->steered.x,
                      d.assist->steered.y);
  if (state.header.stamp.isZero()) state.header.stamp = stamp;
  if (d.assist && d.assist->plan && pose && candidates_pub_.getNumSubscribers() > 0) {
    std_msgs::Header header;
    header.stamp = state.header.stamp;
    header.frame_id = p_.map_frame;
    candidates_pub_.publish(candidatesMessage(*pose, d.assist->steered, *d.assist->plan, p_.dwa.horizon, header));
  }
  fillState(state, d, core);
  cmd_pub_.publish(state.cmd);
  state_pub_.publish(state);
  diagnostic_msgs::DiagnosticArray array;
  array.status.push_back(diagnosticStatus(d, core));
  if (!diagnostics_due_.due(array.status.back().level, array.status.back().message, wall)) return;
  array.header.stamp = ros::Time::now();
  diagnostics_pub_.publish(array);
}

}  // namespace tb_dwa_assist
