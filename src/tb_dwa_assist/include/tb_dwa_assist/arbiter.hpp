// The arbiter's policy without ROS: who drives (the paper's takeover rule, §3.4), what the DWA commands when it
// drives (global path, look-ahead, recovery, back-up, turn direction), and how a drive home ends. The dwa_arbiter
// node feeds it messages and time; tests and in-process runs feed it directly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tb_dwa_assist/astar.hpp"
#include "tb_dwa_assist/dwa.hpp"
#include "tb_dwa_assist/params.hpp"
#include "tb_dwa_assist/stuck.hpp"
#include "tb_dwa_assist/takeover.hpp"

namespace tb_dwa_assist {

// A LaserScan's ranges and layout (no copy).
struct ScanView {
  const float* ranges = nullptr;
  std::size_t count = 0;
  double angle_min = 0.0, angle_increment = 0.0, range_min = 0.0, range_max = 0.0;
};

// The closest valid return (range_max when there is none; 1e9 without a scan).
double closestReturn(const ScanView& scan);

// The closest return the LiDAR (sensor_x ahead of base_footprint) would read after driving `cmd` from here, the
// closest over the arc sampled every 0.05 s for `seconds` (the returns taken as fixed points; range_max without any).
double closestAfter(const ScanView& scan, Velocity cmd, double seconds, double sensor_x);

// The returns as world points, measured from the LiDAR sensor_x ahead of base_footprint at `pose`.
std::vector<Point> scanPoints(const ScanView& scan, const Pose2D& pose, double sensor_x);

// What the DWA side did: followed its plan, turned in place toward free space (stuck, or no admissible arc), or
// turned toward the path before driving (drive home).
enum class AssistMode : std::uint8_t { kPlan, kRecovery, kRotate };
const char* modeName(AssistMode mode);

struct AssistInput {
  Pose2D pose;       // base_footprint in the map frame
  Velocity current;  // from odometry
  ScanView scan;
  double now = 0.0;         // s (sim time)
  Point target;             // the goal, or a point ahead of the robot
  bool has_goal = true;     // plan a path to the target and judge progress on it; false: steer away from the
                            // closest obstacle (the target only where nothing is near)
  bool drive_home = false;  // driving home (no DQN to hand back to): turn in place toward the path when facing
                            // away from it, and recover by moving out of local minima (escape_*)
};

struct AssistCommand {
  Velocity cmd;
  AssistMode mode = AssistMode::kPlan;
  std::optional<DwaResult> plan;  // the arcs scored, when the planner ran
  Point steered;                  // the point the heading term aimed at
  bool no_path = false;           // a map and a goal, but A* found no path: steering straight for the goal
};

class AssistController {
 public:
  explicit AssistController(const ArbiterParams& params);

  // A new map (occupied cells): inflated for A*, its distance field for path costs; the cached path is dropped.
  void setMap(Grid map);
  bool hasMap() const { return !map_.empty(); }
  // Whether A* finds a path (drive home asks before driving).
  bool reachable(Point from, Point to) const;

  // A new goal or map: plan the path again.
  void resetPath() { path_.reset(); }
  // Progress is judged from now on (a takeover starts): forget the stuck timer, a recovery turn and a back-up in
  // progress.
  void restartProgress();
  // Everything: a drive home starts, or time went back.
  void reset();
  // What reset() leaves: the replanning cadence, counted over the whole run.
  int replanCounter() const { return replan_counter_; }
  void restoreReplanCounter(int counter) { replan_counter_ = counter; }

  AssistCommand command(const AssistInput& in);

  const DwaPlanner& planner() const { return planner_; }

 private:
  Velocity safeTurn(const Pose2D& pose, const ObstacleField& field, double w, const DwaConfig& c) const;

  ArbiterParams params_;
  DwaPlanner planner_;
  DwaPlanner home_planner_;  // the same with the drive home's LiDAR clearance (home_sensor_clearance)
  Grid map_, inflated_;
  std::vector<float> clearance_;
  std::optional<std::vector<Point>> path_;
  Point path_goal_;
  int replan_counter_ = 0;
  StuckDetector stuck_;
  double recovery_until_ = 0.0, recovery_w_ = 0.0;
  std::optional<Velocity> escape_;  // the way out chosen as the recovery started (escapeCommand), held through it
  double rotate_sign_ = 0.0;        // the direction of the turn in place in progress (0: none)
  bool rotate_blocked_ = false;     // that turn was blocked both ways: plan arcs until the path is ahead
  bool backing_up_ = false;         // reversing out of the clearance, until backup_margin beyond it
};

// How a drive home ends, checked once per step.
enum class DriveHomeOutcome : std::uint8_t {
  kContinue,
  kReached,
  kPreempted,
  kTimeJump,
  kNoSensors,
  kTimeout,
  kNoPath
};
const char* outcomeName(DriveHomeOutcome outcome);

struct DriveHomeStatus {
  bool preempt_requested = false;
  bool time_jumped = false;       // a scan went back in time since the drive started
  bool fresh = false;             // sensors and pose usable this step
  double remaining = 1e9;         // m to the target
  double since_fresh_wall = 0.0;  // s (wall) since the sensors were last usable
  double elapsed = 0.0;           // s (sim time) since the goal arrived
  double elapsed_wall = 0.0;      // s (wall)
};

struct DriveHomeLimits {
  double tolerance = 0.1, timeout = 120.0, no_sensor_abort = 10.0, wall_limit = 600.0;
};

// A goal's tolerance and timeout (0 or less: the parameter's), with the parameters' no-sensor abort; the wall-time
// limit is five times the timeout, at least 30 s.
DriveHomeLimits driveHomeLimits(double tolerance, double timeout, const ArbiterParams& params);

DriveHomeOutcome judgeDriveHome(const DriveHomeStatus& status, const DriveHomeLimits& limits);

// What a drive home knows at one step.
struct DriveHomeStep {
  std::optional<Pose2D> pose;  // nothing: unknown
  bool fresh = false;          // sensors and pose usable
  bool preempt_requested = false;
  bool time_jumped = false;   // a scan went back in time since the drive started
  double elapsed = 0.0;       // s (sim time) since the goal arrived
  double elapsed_wall = 0.0;  // s (wall)
};

// A drive home's times since the goal arrived (sim, wall: s), less the time a person held the robot: that time is
// neither the drive's nor its timeout's.
class DriveClock {
 public:
  DriveClock(double sim, double wall) : start_sim_(sim), start_wall_(wall), last_sim_(sim), last_wall_(wall) {}
  struct Elapsed {
    double sim = 0.0, wall = 0.0;
  };
  // At a step whose decision was `held` (the time since the last step counts as held).
  Elapsed step(double sim, double wall, bool held);

 private:
  double start_sim_, start_wall_, last_sim_, last_wall_;
  double held_sim_ = 0.0, held_wall_ = 0.0;
};

// One drive home, step by step from the goal's arrival on.
class DriveHome {
 public:
  DriveHome(Point target, DriveHomeLimits limits) : target_(target), limits_(limits) {}
  // judgeDriveHome on this step; kNoPath where it would go on with fresh sensors but `assist`'s map has no path from
  // the pose to the target (walled off or outside the map).
  DriveHomeOutcome judge(const DriveHomeStep& step, const AssistController& assist);
  // The status of the last step judged.
  const DriveHomeStatus& status() const { return status_; }
  Point target() const { return target_; }
  // What the result reports: the first pose known since the goal arrived, and what drove the last command ("none"
  // before any). Arbitration::driveHomeStep keeps them.
  const std::optional<Pose2D>& start() const { return start_; }
  const std::string& controller() const { return controller_; }
  void observe(const std::optional<Pose2D>& pose) {
    if (pose && !start_) start_ = pose;
  }
  void drove(std::string controller) { controller_ = std::move(controller); }
  // "drive home to (x, y) failed (outcome) from (x, y, yaw rad), d m left, controller": a failure as the logs give it.
  std::string failureText(DriveHomeOutcome outcome) const;

 private:
  Point target_;
  DriveHomeLimits limits_;
  DriveHomeStatus status_;
  std::optional<Pose2D> start_;
  std::string controller_ = "none";
  double fresh_at_ = 0.0;  // s (wall, since the goal arrived) when the sensors were last usable
};

}  // namespace tb_dwa_assist
