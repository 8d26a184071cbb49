// The dwa_arbiter node's decisions without ROS: for each DQN command, who drives and with what (stop on unusable
// sensors, the DWA within the takeover distance, else the DQN), and each step of a drive home. The node only turns
// messages, tf and clocks into these inputs and the decisions back into messages; in-process runs call the same.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "tb_dwa_assist/arbiter.hpp"
#include "tb_dwa_assist/hold.hpp"

namespace tb_dwa_assist {

// What drove a command: tb_msgs/ArbiterState's controller constants, in their order.
enum class Controller : std::uint8_t { kDqn, kDwa, kRecovery, kRotate, kDriveHome, kStop, kHeld };
Controller controllerOf(AssistMode mode);
const char* controllerName(Controller controller);  // dqn, dwa, recovery, rotate, drive_home, stop, held

// What the arbiter knows when a command is due.
struct ArbiterInput {
  ScanView scan;                     // the scan the decision answers
  std::optional<Pose2D> pose;        // base_footprint in the map frame at that scan; nothing: unknown
  Velocity current;                  // odometry's velocity
  double now = 0.0;                  // s: the controller's clock
  std::optional<std::string> stale;  // why the sensors cannot be used (ArbiterState.reason); nothing: usable
  std::optional<Hold> hold;          // a person's e-stop or teleop, before anything else; nothing: none
};

struct Decision {
  Controller controller = Controller::kStop;
  std::string reason;                   // ArbiterState.reason
  Velocity cmd;                         // what goes to the robot
  double closest = 0.0;                 // the scan's closest return
  std::optional<AssistCommand> assist;  // the DWA side's command, when it ran
};

struct DriveHomeDecision {
  DriveHomeOutcome outcome = DriveHomeOutcome::kContinue;
  Decision decision;  // the command of this step (a stop once the drive has ended)
};

// What an Arbitration carries from one episode into the next: the takeover rule, the goal, the counters and the
// replanning cadence. The rest starts afresh with each drive home, so between an episode's end and its drive home
// this is all of it: a run continued from a checkpoint taken there decides as the uninterrupted one.
struct ArbitrationState {
  Takeover::State takeover;
  std::optional<Point> goal;
  std::uint32_t dwa_steps = 0, dqn_steps = 0;
  int replan_counter = 0;
};

class Arbitration {
 public:
  explicit Arbitration(const ArbiterParams& params);

  void setMap(Grid map) { assist_.setMap(std::move(map)); }
  // The episode's goal in the map frame (the path is planned again); before the first, the DWA steers 1 m ahead.
  void setGoal(Point goal);
  const std::optional<Point>& goal() const { return goal_; }
  // Time went back (a restarted simulator): no takeover in progress, the controller starts over.
  void restart();

  // The command for the DQN's `dqn`: the hold's while a person holds the robot; a stop when it is not finite or the
  // sensors are stale or the pose unknown (the takeover rule is not consulted then), the DWA's while the takeover rule
  // says so, else the DQN's own.
  Decision decide(const ArbiterInput& in, Velocity dqn);

  // A drive home starts: the controller forgets the last episode.
  DriveHome startDriveHome(Point target, double tolerance, double timeout);
  // One step of it: its outcome on `step`, and while it goes on, the command (the DWA's with usable sensors, a stop
  // with the stale reason otherwise). Time inputs are the step's; `in.stale` is what makes `step.fresh` false. While
  // held the drive is neither judged nor driven (the caller leaves the held time out of `step`'s elapsed times).
  // `home` keeps the start pose and what drove for the result.
  DriveHomeDecision driveHomeStep(DriveHome& home, const DriveHomeStep& step, const ArbiterInput& in);

  ArbitrationState state() const;
  // A fresh Arbitration's state set to `state` (throws std::invalid_argument for negative counts).
  void restore(const ArbitrationState& state);

  const ArbiterParams& params() const { return params_; }
  const AssistController& assist() const { return assist_; }
  const Takeover& takeover() const { return takeover_; }
  std::uint32_t dwaSteps() const { return dwa_steps_; }
  std::uint32_t dqnSteps() const { return dqn_steps_; }

 private:
  AssistCommand assistCommand(const ArbiterInput& in, Point target, bool has_goal, bool drive_home);
  DriveHomeDecision driveHomeDecision(DriveHome& home, const DriveHomeStep& step, const ArbiterInput& in);

  ArbiterParams params_;
  Takeover takeover_;
  AssistController assist_;
  std::optional<Point> goal_;
  std::uint32_t dwa_steps_ = 0, dqn_steps_ = 0;
};

}  // namespace tb_dwa_assist
