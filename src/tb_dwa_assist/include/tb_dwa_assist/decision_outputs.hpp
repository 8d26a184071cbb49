// The dwa_arbiter node's output side: each decision as /cmd_vel, dwa/state, /diagnostics and, for views (live_view,
// bags), dwa/candidates. ROS-side: built into the node, never into tb_dwa_core. Called with the node's mutex held.
#pragma once

#include <geometry_msgs/Twist.h>
#include <ros/ros.h>
#include <tb_msgs/ArbiterState.h>

#include <optional>
#include <string>

#include "tb_dwa_assist/arbitration.hpp"
#include "tb_dwa_assist/params.hpp"
#include "tb_dwa_assist/sensor_log.hpp"

namespace tb_dwa_assist {

class DecisionOutputs {
 public:
  DecisionOutputs(ros::NodeHandle& nh, const ArbiterParams& params);

  // A command outside any decision (an e-stop at once, teleop on a robot).
  void command(const geometry_msgs::Twist& cmd) const { cmd_pub_.publish(cmd); }

  // `decision` with the core's counters into `state` (a zero stamp becomes `stamp`), then published. Every arc the
  // DWA scored, with its terms, only while someone listens, as Nav2's DWB publishes critic scores; /diagnostics on
  // each change of level or message, and once a second (wall) otherwise.
  void publish(const Decision& decision, tb_msgs::ArbiterState& state, const std::optional<Pose2D>& pose,
               const Arbitration& core, const ros::Time& stamp, double wall);

 private:
  const ArbiterParams& p_;
  ros::Publisher cmd_pub_, state_pub_, candidates_pub_, diagnostics_pub_;
  ChangeGate diagnostics_due_;
};

}  // namespace tb_dwa_assist
