// The dwa_arbiter node's translations between ROS messages and parameters and the tb_dwa_core types. ROS-side:
// built into the node, never into tb_dwa_core.
#pragma once

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <geometry_msgs/Pose2D.h>
#include <geometry_msgs/Transform.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/node_handle.h>
#include <sensor_msgs/LaserScan.h>
#include <std_msgs/Header.h>
#include <tb_msgs/ArbiterState.h>
#include <tb_msgs/DriveHomeAction.h>
#include <tb_msgs/DwaCandidates.h>

#include <cstdint>
#include <string>

#include "tb_dwa_assist/arbiter.hpp"
#include "tb_dwa_assist/arbitration.hpp"
#include "tb_dwa_assist/params.hpp"

namespace tb_dwa_assist {

// The node's private parameters (nested mappings as "planner/max_v"), checked with validate(); an unknown key or a
// bad value throws std::invalid_argument naming it.
ArbiterParams loadParams(const ros::NodeHandle& pnh);

// The occupied cells of a map; a rotated origin throws std::invalid_argument.
Grid gridOf(const nav_msgs::OccupancyGrid& map, const ArbiterParams& params);

// The scan's ranges and layout, valid while `scan` lives.
ScanView scanView(const sensor_msgs::LaserScan& scan);

Pose2D poseOf(const geometry_msgs::Transform& t);
geometry_msgs::Pose2D pose2D(const Pose2D& p);
geometry_msgs::Twist twist(const Velocity& v);

// A decision's controller as tb_msgs::ArbiterState names it.
std::uint8_t controllerConstant(Controller controller);

// The decision and the core's counters into `state` (its header and dqn_cmd are the caller's).
void fillState(tb_msgs::ArbiterState& state, const Decision& decision, const Arbitration& core);

// The action's outcome constants, so a caller can compare with tb_msgs::DriveHomeResult::REACHED and the rest.
std::string outcomeConstant(DriveHomeOutcome outcome);

// The result of a drive home that ended with `outcome` on the scan stamped `last_scan`.
tb_msgs::DriveHomeResult driveHomeResult(DriveHomeOutcome outcome, const DriveHome& home, const ros::Time& last_scan);

// What a drive home in progress reports: the distance left and what drove the last command.
tb_msgs::DriveHomeFeedback driveHomeFeedback(const DriveHome& home);

// The decision as the arbiter's /diagnostics status (rqt_robot_monitor): OK while the DQN or the DWA drive, WARN
// while a person holds the robot, ERROR while it is stopped, the reason as the message for those two.
diagnostic_msgs::DiagnosticStatus diagnosticStatus(const Decision& decision, const Arbitration& core);

// Every scored arc with its terms, planned from `pose` toward `target` over `horizon` s, in `header`.
tb_msgs::DwaCandidates candidatesMessage(const Pose2D& pose, const Point& target, const DwaResult& result,
                                         double horizon, const std_msgs::Header& header);

}  // namespace tb_dwa_assist
