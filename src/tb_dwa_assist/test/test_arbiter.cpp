#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "maze.hpp"
#include "tb_dwa_assist/arbiter.hpp"

using namespace tb_dwa_assist;
using test::wallAhead;
using test::WallScan;

namespace {

AssistInput at(const Pose2D& pose, const ScanView& scan, Point target, double now = 0.0) {
  AssistInput in;
  in.pose = pose;
  in.scan = scan;
  in.target = target;
  in.now = now;
  return in;
}

}  // namespace

TEST(Scan, ClosestReturnSkipsInvalidRanges) {
  WallScan s = wallAhead(0.5);
  s.ranges[3] = 0.0f;  // a no-return as hls_lfcd_lds_driver reports it
  s.ranges[4] = std::nanf("");
  EXPECT_NEAR(closestReturn(s.view()), 0.5, 1e-6);
  EXPECT_EQ(closestReturn(ScanView{}), 1e9);
}

TEST(Scan, PointsAreMeasuredFromTheLidar) {
  const WallScan s = wallAhead(0.5);
  const auto pts = scanPoints(s.view(), {1.0, 0.0, 0.0}, -0.032);
  ASSERT_FALSE(pts.empty());
  EXPECT_NEAR(pts.front().x, 1.0 - 0.032 + 0.5, 1e-6);  // beam 0, straight ahead
}

TEST(Takeover, ThePapersRuleAtSeventeenCentimetresCountingRuns) {
  Takeover t(0.17);
  EXPECT_FALSE(t.update(0.30).dwa);
  const auto first = t.update(0.17f);  // float32 scan value of 0.17 counts
  EXPECT_TRUE(first.dwa);
  EXPECT_TRUE(first.new_takeover);
  const auto second = t.update(0.16);
  EXPECT_TRUE(second.dwa);
  EXPECT_FALSE(second.new_takeover);
  EXPECT_EQ(t.takeovers(), 1u);
  t.reset();
  EXPECT_FALSE(t.dwaInCharge());
  EXPECT_TRUE(t.update(0.15).new_takeover);
  EXPECT_EQ(t.takeovers(), 2u);
}

TEST(Takeover, HandsBackOnlyOnceClearOfTheReleaseDistanceForConsecutiveScans) {
  const HandBack rule{0.05, 2, 0};
  Takeover t(0.17, rule);
  ASSERT_TRUE(t.update(0.16).new_takeover);
  EXPECT_TRUE(t.update(0.18).dwa);  // above 0.17 but within the release distance (0.22): the DWA keeps driving
  EXPECT_TRUE(t.update(0.23).dwa);  // one scan beyond it
  EXPECT_TRUE(t.update(0.21).dwa);  // a noisy minimum back within: the count starts over
  EXPECT_TRUE(t.update(0.23).dwa);
  const auto back = t.update(0.24);  // the second in a row
  EXPECT_FALSE(back.dwa);
  EXPECT_FALSE(t.update(0.19).dwa);  // the DQN drives again until the paper's rule fires
  EXPECT_TRUE(t.update(0.17).new_takeover);
  EXPECT_EQ(t.takeovers(), 2u);
}

TEST(Takeover, AfterMaxAssistStepsThePapersRuleHandsBack) {
  Takeover t(0.17, HandBack{0.05, 2, 3});
  ASSERT_TRUE(t.update(0.16).dwa);
  EXPECT_TRUE(t.update(0.19).dwa);
  EXPECT_TRUE(t.update(0.19).dwa);
  EXPECT_FALSE(t.update(0.19).dwa);  // 3 DWA steps driven, above 0.17: the DQN's turn
  ASSERT_TRUE(t.update(0.12).new_takeover);
  EXPECT_TRUE(t.update(0.15).dwa);
  EXPECT_TRUE(t.update(0.16).dwa);
  EXPECT_TRUE(t.update(0.165).dwa);  // past the limit but still within 0.17: the paper's rule keeps the DWA
}

TEST(Takeover, BadRulesAreClearErrors) {
  EXPECT_THROW(Takeover(-0.1), std::invalid_argument);
  EXPECT_THROW(Takeover(0.17, HandBack{0.05, 0, 50}), std::invalid_argument);
  EXPECT_THROW(Takeover(0.17, HandBack{-0.01, 2, 50}), std::invalid_argument);
  EXPECT_NO_THROW(Takeover(0.0));  // 0: the DWA never takes over
}

TEST(Assist, NearAWallItDrivesNoFasterThanItCanStopBeforeContact) {
  AssistController c{ArbiterParams{}};
  // the wall 3 cm outside the LiDAR disc (0.18 m from the LiDAR), the target beyond it
  const WallScan s = wallAhead(ArbiterParams{}.dwa.footprint.sensor_radius + 0.03);
  const AssistCommand cmd = c.command(at({0, 0, 0}, s.view(), {2.0, 0.0}));
  ASSERT_EQ(cmd.mode, AssistMode::kPlan);
  ASSERT_TRUE(cmd.plan && cmd.plan->found);
  const Candidate& best = cmd.plan->candidates[static_cast<std::size_t>(cmd.plan->best)];
  EXPECT_TRUE(best.admissible);
  // one period at v, then braking at acc_v, ends before the first contact along the arc
  const double acc = std::min(c.planner().config().planner.acc_v, c.planner().config().robot.acc_v);
  EXPECT_LE(cmd.cmd.v * 0.2 + cmd.cmd.v * cmd.cmd.v / (2 * acc), best.gap.distance_to_hit + 1e-9);
  EXPECT_LT(cmd.cmd.v, 0.05);
}

TEST(Assist, InsideTheClearanceItBacksOut) {
  AssistController c{ArbiterParams{}};
  const WallScan s = wallAhead(0.12);
  const AssistCommand cmd = c.command(at({0, 0, 0}, s.view(), {2.0, 0.0}));
  EXPECT_EQ(cmd.mode, AssistMode::kRecovery);
  EXPECT_LT(cmd.cmd.v, 0.0);
  EXPECT_EQ(cmd.cmd.w, 0.0);
}

TEST(Assist, OnceBackingOutItGoesOnToAMarginBeyondTheClearance) {
  ArbiterParams p;
  p.escape_speed = 0.0;  // the back-up alone (an escape would hold its way out through the calls below)
  const double edge = p.dwa.footprint.sensor_radius + 0.016;  // just outside, as the field reads it (1.4 cells)
  AssistController c{p};
  // Clear by a few millimetres: nothing to back out of (no arc may be admissible there: it turns in place).
  EXPECT_GE(c.command(at({0, 0, 0}, wallAhead(edge + 0.005).view(), {2.0, 0.0})).cmd.v, 0.0);
  // Inside: it backs out, and goes on while less than backup_margin beyond the edge.
  EXPECT_LT(c.command(at({0, 0, 0}, wallAhead(edge - 0.01).view(), {2.0, 0.0})).cmd.v, 0.0);
  EXPECT_LT(c.command(at({0, 0, 0}, wallAhead(edge + 0.005).view(), {2.0, 0.0})).cmd.v, 0.0);
  EXPECT_EQ(c.command(at({0, 0, 0}, wallAhead(edge + p.backup_margin + 0.01).view(), {2.0, 0.0})).mode,
            AssistMode::kPlan);
}

TEST(Assist, DrivingHomeWithNoAdmissibleArcCloseToAWallItMovesOutAndHoldsThatWayOut) {
  // Facing a wall a few millimetres outside the LiDAR disc, the target through it: no arc is admissible, and
  // turning in place alone leaves the robot where it is. Driving home it moves out, farther from the wall, and
  // keeps the same command for the recovery time instead of choosing again each step. Driving home with the
  // takeover's LiDAR disc, so that one wall distance is just outside both.
  ArbiterParams p;
  p.home_sensor_clearance = p.dwa.footprint.sensor_radius;
  const double edge = p.dwa.footprint.sensor_radius + 0.016;
  const WallScan near = wallAhead(edge + 0.005);
  auto home = [&](const ScanView& scan, double now) {
    AssistInput in = at({0, 0, 0}, scan, {2.0, 0.0}, now);
    in.drive_home = true;
    in.has_goal = true;
    return in;
  };
  AssistController c{p};
  const AssistCommand first = c.command(home(near.view(), 0.0));
  ASSERT_EQ(first.mode, AssistMode::kRecovery);
  EXPECT_LT(first.cmd.v, 0.0);  // away from the wall ahead
  const AssistCommand held = c.command(home(near.view(), 0.4));
  EXPECT_EQ(held.mode, AssistMode::kRecovery);
  EXPECT_EQ(held.cmd.v, first.cmd.v);
  EXPECT_EQ(held.cmd.w, first.cmd.w);
  // after the recovery time the planner decides again
  EXPECT_EQ(c.command(home(wallAhead(0.6).view(), p.recovery_time + 0.1)).mode, AssistMode::kPlan);
  // A takeover (the DQN waits to be handed back) and a drive home without escape_speed only turn.
  AssistController takeover{p};
  EXPECT_EQ(takeover.command(at({0, 0, 0}, near.view(), {2.0, 0.0}, 0.0)).cmd.v, 0.0);
  ArbiterParams turn_only = p;
  turn_only.escape_speed = 0.0;
  AssistController t{turn_only};
  EXPECT_EQ(t.command(home(near.view(), 0.0)).cmd.v, 0.0);
}

TEST(Assist, WithoutAGoalItSteersAwayFromTheClosestObstacle) {
  AssistController c{ArbiterParams{}};
  const WallScan s = wallAhead(0.25);
  AssistInput in = at({0, 0, 0}, s.view(), {1.0, 0.0});  // the point ahead, through the wall
  in.has_goal = false;
  const AssistCommand cmd = c.command(in);
  EXPECT_LT(cmd.steered.x, -0.5);  // away from the wall, not on through it
}

TEST(Assist, InOpenSpaceItPlansTowardTheTarget) {
  AssistController c{ArbiterParams{}};
  const WallScan s = wallAhead(3.4);
  const AssistCommand cmd = c.command(at({0, 0, 0}, s.view(), {1.0, 0.0}));
  EXPECT_EQ(cmd.mode, AssistMode::kPlan);
  ASSERT_TRUE(cmd.plan.has_value());
  EXPECT_TRUE(cmd.plan->found);
  EXPECT_GT(cmd.cmd.v, 0.0);
}

TEST(Assist, DriveHomeTurnsTowardAPathBehindItAndKeepsTheDirection) {
  AssistController c{ArbiterParams{}};
  const WallScan s = wallAhead(3.4);
  AssistInput in = at({0, 0, 0}, s.view(), {-1.0, 0.05});
  in.drive_home = true;
  const AssistCommand first = c.command(in);
  EXPECT_EQ(first.mode, AssistMode::kRotate);
  EXPECT_EQ(first.cmd.v, 0.0);
  ASSERT_NE(first.cmd.w, 0.0);
  in.target = {-1.0, -0.05};  // the short way is now the other way: the turn in progress goes on
  const AssistCommand second = c.command(in);
  EXPECT_EQ(second.mode, AssistMode::kRotate);
  EXPECT_EQ(std::signbit(second.cmd.w), std::signbit(first.cmd.w));
}

TEST(Assist, WithTheMazeMapItFollowsTheGlobalPath) {
  AssistController c{ArbiterParams{}};
  c.setMap(test::mazeGrid());
  ASSERT_TRUE(c.hasMap());
  EXPECT_TRUE(c.reachable({0.0, 0.0}, {2.7, 1.8}));
  EXPECT_FALSE(c.reachable({0.0, 0.0}, {3.15, 0.9}));  // the walled-in router
  const WallScan open = wallAhead(3.4);
  // from the start the path to the right corridor goes up the left corridor first: the steered point is up, not right
  const AssistCommand cmd = c.command(at({0.0, 0.0, M_PI / 2}, open.view(), {2.7, 0.2}));
  EXPECT_FALSE(cmd.no_path);
  EXPECT_GT(cmd.steered.y, 0.2);
  EXPECT_LT(cmd.steered.x, 0.5);
}

TEST(Assist, StuckForLongerThanTheWindowItTurnsTowardFreeSpace) {
  ArbiterParams p;
  p.stuck_time = 1.0;
  AssistController c{p};
  const WallScan s = wallAhead(3.4);
  AssistCommand cmd;
  for (double t = 0.0; t <= 1.5; t += 0.2) cmd = c.command(at({0, 0, 0}, s.view(), {1.0, 0.0}, t));  // never moves
  EXPECT_EQ(cmd.mode, AssistMode::kRecovery);
  EXPECT_EQ(cmd.cmd.v, 0.0);
  // the recovery turn lasts recovery_time, then planning resumes; restartProgress() forgets it at once
  c.restartProgress();
  EXPECT_EQ(c.command(at({0, 0, 0}, s.view(), {1.0, 0.0}, 1.7)).mode, AssistMode::kPlan);
}

TEST(DriveHome, OutcomesInTheirOrder) {
  const DriveHomeLimits lim{0.1, 120.0, 10.0, 600.0};
  DriveHomeStatus s;
  s.fresh = true;
  s.remaining = 0.5;
  EXPECT_EQ(judgeDriveHome(s, lim), DriveHomeOutcome::kContinue);
  s.remaining = 0.08;
  EXPECT_EQ(judgeDriveHome(s, lim), DriveHomeOutcome::kReached);
  s.time_jumped = true;
  EXPECT_EQ(judgeDriveHome(s, lim), DriveHomeOutcome::kTimeJump);
  s.preempt_requested = true;
  EXPECT_EQ(judgeDriveHome(s, lim), DriveHomeOutcome::kPreempted);
  DriveHomeStatus late;
  late.fresh = true;
  late.remaining = 0.5;
  late.elapsed = 121.0;
  EXPECT_EQ(judgeDriveHome(late, lim), DriveHomeOutcome::kTimeout);
  late.fresh = false;
  EXPECT_EQ(judgeDriveHome(late, lim), DriveHomeOutcome::kNoSensors);
  DriveHomeStatus blind;
  blind.since_fresh_wall = 11.0;
  EXPECT_EQ(judgeDriveHome(blind, lim), DriveHomeOutcome::kNoSensors);
  EXPECT_STREQ(outcomeName(DriveHomeOutcome::kNoPath), "no_path");
}

TEST(Takeover, TheReasonSaysWhyTheDwaDrives) {
  Takeover t(0.17, HandBack{0.05, 2, 0});
  const Takeover::Decision in = t.update(0.12);
  EXPECT_EQ(t.reason(0.12, in), "closest 0.120000 <= 0.170000");
  const Takeover::Decision holding = t.update(0.19);
  ASSERT_TRUE(holding.dwa);
  EXPECT_EQ(t.reason(0.19, holding), "handing back once closest > 0.220000 for 2 scans");
}

TEST(DriveHome, AGoalsLimitsFallBackOnTheParameters) {
  ArbiterParams p;
  p.home_tolerance = 0.2;
  p.home_timeout = 4.0;
  p.no_sensor_abort = 7.0;
  const DriveHomeLimits defaults = driveHomeLimits(0.0, 0.0, p);
  EXPECT_EQ(defaults.tolerance, 0.2);
  EXPECT_EQ(defaults.timeout, 4.0);
  EXPECT_EQ(defaults.no_sensor_abort, 7.0);
  EXPECT_EQ(defaults.wall_limit, 30.0);  // at least 30 s of wall time
  const DriveHomeLimits goal = driveHomeLimits(0.05, 60.0, p);
  EXPECT_EQ(goal.tolerance, 0.05);
  EXPECT_EQ(goal.timeout, 60.0);
  EXPECT_EQ(goal.wall_limit, 300.0);
}

TEST(DriveHome, WallTimeWithoutSensorsCountsFromTheLastUsableStep) {
  const AssistController assist{ArbiterParams{}};  // no map: every target reachable
  DriveHome home({1.0, 0.0}, DriveHomeLimits{0.1, 120.0, 10.0, 600.0});
  DriveHomeStep step;
  step.pose = Pose2D{0.0, 0.0, 0.0};
  step.fresh = true;
  step.elapsed = 0.2;
  step.elapsed_wall = 0.05;
  EXPECT_EQ(home.judge(step, assist), DriveHomeOutcome::kContinue);
  EXPECT_DOUBLE_EQ(home.status().remaining, 1.0);
  EXPECT_EQ(home.status().since_fresh_wall, 0.0);
  DriveHomeStep blind;
  blind.elapsed = 0.4;
  blind.elapsed_wall = 9.05;
  EXPECT_EQ(home.judge(blind, assist), DriveHomeOutcome::kContinue);
  EXPECT_EQ(home.status().remaining, 1e9);  // no pose: never "reached"
  EXPECT_DOUBLE_EQ(home.status().since_fresh_wall, 9.0);
  blind.elapsed_wall = 10.04;
  EXPECT_EQ(home.judge(blind, assist), DriveHomeOutcome::kContinue);  // 9.99 s since the last usable step
  DriveHome never({1.0, 0.0}, DriveHomeLimits{0.1, 120.0, 10.0, 600.0});
  EXPECT_EQ(never.judge(blind, assist), DriveHomeOutcome::kNoSensors);  // never usable: counted from the goal
  blind.elapsed_wall = 10.1;
  EXPECT_EQ(home.judge(blind, assist), DriveHomeOutcome::kNoSensors);
}

TEST(DriveHome, ATargetTheMapHasNoPathToEndsIt) {
  AssistController assist{ArbiterParams{}};
  assist.setMap(test::mazeGrid());
  const DriveHomeLimits lim{0.1, 120.0, 10.0, 600.0};
  DriveHomeStep step;
  step.pose = Pose2D{0.0, 0.0, 0.0};
  step.fresh = true;
  EXPECT_EQ(DriveHome({2.7, 1.8}, lim).judge(step, assist), DriveHomeOutcome::kContinue);
  DriveHome walled_in({3.15, 0.9}, lim);  // the router
  EXPECT_EQ(walled_in.judge(step, assist), DriveHomeOutcome::kNoPath);
  step.fresh = false;  // without sensors the pose cannot say
  EXPECT_EQ(walled_in.judge(step, assist), DriveHomeOutcome::kContinue);
  step.fresh = true;
  step.preempt_requested = true;  // the other outcomes come first
  EXPECT_EQ(walled_in.judge(step, assist), DriveHomeOutcome::kPreempted);
}

TEST(Geometry, ComposeAppliesTheParentsRotationThenItsOffset) {
  const Pose2D p = compose({1.0, 2.0, M_PI / 2}, {0.5, 0.0, M_PI});
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.5, 1e-12);
  EXPECT_NEAR(p.yaw, -M_PI / 2, 1e-12);  // wrapped into [-pi, pi)
}
