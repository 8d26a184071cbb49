#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "maze.hpp"
#include "tb_dwa_assist/arbitration.hpp"

using namespace tb_dwa_assist;
using test::wallAhead;
using test::WallScan;

namespace {

ArbiterInput sensing(const ScanView& scan, Pose2D pose = {0.0, 0.0, 0.0}, double now = 0.0) {
  ArbiterInput in;
  in.scan = scan;
  in.pose = pose;
  in.now = now;
  return in;
}

const Velocity kForward{0.15, 0.0};

}  // namespace

TEST(Arbitration, TheDqnDrivesUntilTheClosestReturnIsWithinTheTakeoverDistance) {
  Arbitration a{ArbiterParams{}};
  const WallScan far = wallAhead(0.6), near = wallAhead(0.16);
  const Decision clear = a.decide(sensing(far.view()), kForward);
  EXPECT_EQ(clear.controller, Controller::kDqn);
  EXPECT_EQ(clear.cmd.v, kForward.v);
  EXPECT_FALSE(clear.assist.has_value());
  EXPECT_NEAR(clear.closest, 0.6, 1e-6);
  const Decision taken = a.decide(sensing(near.view()), kForward);
  EXPECT_NE(taken.controller, Controller::kDqn);
  EXPECT_NE(taken.controller, Controller::kStop);
  ASSERT_TRUE(taken.assist.has_value());
  EXPECT_EQ(taken.cmd.v, taken.assist->cmd.v);
  EXPECT_LE(taken.cmd.v, 0.0);  // not on into the wall
  EXPECT_NE(taken.reason.find("<= 0.17"), std::string::npos) << taken.reason;
  EXPECT_EQ(a.takeover().takeovers(), 1u);
  EXPECT_EQ(a.dqnSteps(), 1u);
  EXPECT_EQ(a.dwaSteps(), 1u);
  // The hand-back needs release_scans scans beyond takeover + margin: one clear scan is not enough.
  EXPECT_NE(a.decide(sensing(far.view()), kForward).controller, Controller::kDqn);
  EXPECT_EQ(a.decide(sensing(far.view()), kForward).controller, Controller::kDqn);
}

TEST(Arbitration, StopsOnABadCommandStaleSensorsOrNoPoseWithoutConsultingTheRule) {
  Arbitration a{ArbiterParams{}};
  const WallScan near = wallAhead(0.16);
  const Decision nan = a.decide(sensing(near.view()), {std::numeric_limits<double>::quiet_NaN(), 0.0});
  EXPECT_EQ(nan.controller, Controller::kStop);
  EXPECT_EQ(nan.reason, "non-finite DQN command");
  ArbiterInput stale = sensing(near.view());
  stale.stale = "scan 0.8 s old";
  const Decision old = a.decide(stale, kForward);
  EXPECT_EQ(old.controller, Controller::kStop);
  EXPECT_EQ(old.reason, "scan 0.8 s old");
  EXPECT_EQ(old.cmd.v, 0.0);
  EXPECT_EQ(old.cmd.w, 0.0);
  ArbiterInput lost = sensing(near.view());
  lost.pose.reset();
  EXPECT_EQ(a.decide(lost, kForward).controller, Controller::kStop);
  EXPECT_EQ(a.takeover().takeovers(), 0u);  // a stop is not a takeover
  EXPECT_EQ(a.dwaSteps() + a.dqnSteps(), 0u);
}

TEST(Arbitration, RestartForgetsATakeoverInProgress) {
  Arbitration a{ArbiterParams{}};
  const WallScan near = wallAhead(0.16), far = wallAhead(0.6);
  a.decide(sensing(near.view()), kForward);
  ASSERT_TRUE(a.takeover().dwaInCharge());
  a.restart();
  EXPECT_EQ(a.decide(sensing(far.view()), kForward).controller, Controller::kDqn);
}

TEST(Arbitration, BeforeTheFirstGoalTheDwaSteersAwayAfterwardsForTheGoal) {
  Arbitration a{ArbiterParams{}};
  const WallScan near = wallAhead(0.17);  // within the takeover distance, outside the keep-out (no back-up)
  const Decision before = a.decide(sensing(near.view()), kForward);
  ASSERT_TRUE(before.assist.has_value());
  EXPECT_LT(before.assist->steered.x, 0.0);  // away from the wall ahead, not the point 1 m ahead
  a.setGoal({0.0, 2.0});
  ASSERT_TRUE(a.goal().has_value());
  const Decision after = a.decide(sensing(near.view()), kForward);
  ASSERT_TRUE(after.assist.has_value());
  EXPECT_NEAR(after.assist->steered.y, 2.0, 1e-9);  // no map: straight for the goal
}

TEST(Arbitration, WithTakeoverTargetAwayTheDwaSteersAwayFromTheWallEvenWithAGoal) {
  ArbiterParams p;
  setParam(p, "takeover_target", std::string("away"));
  Arbitration a{p};
  a.setGoal({0.0, 2.0});
  const WallScan near = wallAhead(0.17);
  const Decision taken = a.decide(sensing(near.view()), kForward);
  ASSERT_TRUE(taken.assist.has_value());
  EXPECT_LT(taken.assist->steered.x, 0.0);  // away from the wall ahead, not for the goal at (0, 2)
  EXPECT_LT(taken.assist->steered.y, 1.0);
}

TEST(Arbitration, ADriveHomeStepCommandsUntilTheOutcomeThenStops) {
  Arbitration a{ArbiterParams{}};
  const WallScan open = wallAhead(3.4);
  DriveHome home = a.startDriveHome({1.0, 0.0}, 0.0, 0.0);
  DriveHomeStep step;
  step.pose = Pose2D{0.0, 0.0, 0.0};
  step.fresh = true;
  const DriveHomeDecision going = a.driveHomeStep(home, step, sensing(open.view()));
  EXPECT_EQ(going.outcome, DriveHomeOutcome::kContinue);
  EXPECT_EQ(going.decision.controller, Controller::kDriveHome);
  EXPECT_EQ(going.decision.reason, "drive_home");
  EXPECT_GT(going.decision.cmd.v, 0.0);
  // Stale sensors: a stop that says why, and the drive goes on.
  ArbiterInput stale = sensing(open.view());
  stale.stale = "no /odom";
  step.fresh = false;
  const DriveHomeDecision blind = a.driveHomeStep(home, step, stale);
  EXPECT_EQ(blind.outcome, DriveHomeOutcome::kContinue);
  EXPECT_EQ(blind.decision.reason, "no /odom");
  EXPECT_EQ(blind.decision.cmd.v, 0.0);
  // Within the parameters' tolerance (0.1 m): reached, and a stop.
  step.pose = Pose2D{0.95, 0.0, 0.0};
  step.fresh = true;
  const DriveHomeDecision there = a.driveHomeStep(home, step, sensing(open.view(), *step.pose));
  EXPECT_EQ(there.outcome, DriveHomeOutcome::kReached);
  EXPECT_EQ(there.decision.cmd.v, 0.0);
  EXPECT_EQ(there.decision.cmd.w, 0.0);
  EXPECT_FALSE(there.decision.assist.has_value());
}

TEST(Arbitration, ADriveHomeKeepsItsStartAndWhatDroveLastForTheResult) {
  Arbitration a{ArbiterParams{}};
  const WallScan open = wallAhead(3.4);
  DriveHome home = a.startDriveHome({1.0, 0.0}, 0.0, 60.0);
  EXPECT_FALSE(home.start().has_value());
  EXPECT_EQ(home.controller(), "none");
  DriveHomeStep step;  // the pose not known yet: no start
  a.driveHomeStep(home, step, sensing(open.view()));
  EXPECT_FALSE(home.start().has_value());
  step.pose = Pose2D{0.2, -0.1, 0.5};
  step.fresh = true;
  a.driveHomeStep(home, step, sensing(open.view(), *step.pose));
  ASSERT_TRUE(home.start().has_value());
  EXPECT_EQ(home.controller(), "drive_home");
  ArbiterInput stale = sensing(open.view(), *step.pose);
  stale.stale = "no /odom";
  step.fresh = false;
  step.pose = Pose2D{0.3, 0.0, 0.0};
  a.driveHomeStep(home, step, stale);
  EXPECT_EQ(home.controller(), "no /odom");
  // The drive that ends keeps what drove the command before it, and the first pose.
  step.fresh = true;
  step.elapsed = 61.0;
  const DriveHomeDecision late = a.driveHomeStep(home, step, sensing(open.view(), *step.pose));
  EXPECT_EQ(late.outcome, DriveHomeOutcome::kTimeout);
  EXPECT_EQ(home.controller(), "no /odom");
  EXPECT_DOUBLE_EQ(home.start()->x, 0.2);
  EXPECT_EQ(home.failureText(late.outcome),
            "drive home to (1.00, 0.00) failed (timeout) from (0.20, -0.10, 0.50 rad), 0.70 m left, no /odom");
}

TEST(Arbitration, ControllerNamesFollowTheMessagesConstants) {
  EXPECT_STREQ(controllerName(Controller::kDqn), "dqn");
  EXPECT_STREQ(controllerName(Controller::kStop), "stop");
  EXPECT_EQ(controllerOf(AssistMode::kPlan), Controller::kDwa);
  EXPECT_EQ(controllerOf(AssistMode::kRecovery), Controller::kRecovery);
  EXPECT_EQ(controllerOf(AssistMode::kRotate), Controller::kRotate);
}

TEST(Arbitration, ClosestAfterFollowsTheCommandsArcFromTheLidar) {
  const WallScan wall = wallAhead(0.3);
  const double sensor_x = ArbiterParams{}.dwa.footprint.sensor_x;
  EXPECT_NEAR(closestAfter(wall.view(), kForward, 0.2, sensor_x), 0.27, 1e-3);      // 3 cm on
  EXPECT_NEAR(closestAfter(wall.view(), {-0.1, 0.0}, 0.2, sensor_x), 0.305, 1e-3);  // its first sample, at 0.05 s
  EXPECT_NEAR(closestAfter(wall.view(), {0.0, 1.5}, 0.2, sensor_x), 0.2986, 1e-3);  // the LiDAR swings 1.4 mm on
  EXPECT_EQ(closestAfter(ScanView{}, kForward, 0.2, sensor_x), 1e9);
}

TEST(Arbitration, WithALookaheadTheDwaTakesOverBeforeTheDqnsStepEndsWithinTheDistance) {
  ArbiterParams params;
  const WallScan near = wallAhead(0.19);  // beyond 0.17 m now; 0.16 m after a forward step of 0.2 s
  Arbitration paper{params};
  EXPECT_EQ(paper.decide(sensing(near.view()), kForward).controller, Controller::kDqn);
  params.takeover_lookahead = 0.2;
  Arbitration ahead{params};
  EXPECT_EQ(ahead.decide(sensing(near.view()), {0.0, 1.5}).controller, Controller::kDqn);  // turning: stays out
  const Decision taken = ahead.decide(sensing(near.view()), kForward);
  EXPECT_NE(taken.controller, Controller::kDqn);
  EXPECT_NEAR(taken.closest, 0.19, 1e-6);  // what the scan says, not the prediction
  EXPECT_NE(taken.reason.find("the DQN's command would bring it there"), std::string::npos) << taken.reason;
  EXPECT_EQ(ahead.takeover().takeovers(), 1u);
}

TEST(Arbitration, AStateTakenBetweenEpisodesContinuesAsTheUninterruptedRun) {
  Arbitration a{ArbiterParams{}};
  a.setGoal({2.0, 0.0});
  const WallScan near = wallAhead(0.16), far = wallAhead(0.6);
  for (int i = 0; i < 3; ++i) a.decide(sensing(near.view(), {0.0, 0.0, 0.0}, 0.2 * i), kForward);
  a.decide(sensing(far.view(), {0.0, 0.0, 0.0}, 0.6), kForward);  // one clear scan: still the DWA's (2 needed)
  const ArbitrationState saved = a.state();
  EXPECT_TRUE(saved.takeover.in_charge);
  EXPECT_EQ(saved.takeover.clear, 1);
  EXPECT_EQ(saved.dwa_steps, 4u);
  Arbitration b{ArbiterParams{}};
  b.restore(saved);
  for (Arbitration* x : {&a, &b}) x->startDriveHome({0.0, 0.0}, 0.0, 0.0);
  for (int i = 0; i < 4; ++i) {
    const WallScan& scan = i % 2 ? near : far;
    const Decision da = a.decide(sensing(scan.view(), {0.0, 0.0, 0.0}, 1.0 + 0.2 * i), kForward);
    const Decision db = b.decide(sensing(scan.view(), {0.0, 0.0, 0.0}, 1.0 + 0.2 * i), kForward);
    EXPECT_EQ(da.controller, db.controller) << i;
    EXPECT_EQ(da.reason, db.reason) << i;
    EXPECT_EQ(da.cmd.v, db.cmd.v) << i;
    EXPECT_EQ(da.cmd.w, db.cmd.w) << i;
  }
  const ArbitrationState sa = a.state(), sb = b.state();
  EXPECT_EQ(sa.takeover.takeovers, sb.takeover.takeovers);
  EXPECT_EQ(sa.dwa_steps, sb.dwa_steps);
  EXPECT_EQ(sa.dqn_steps, sb.dqn_steps);
  EXPECT_EQ(sa.replan_counter, sb.replan_counter);
  ArbitrationState bad = saved;
  bad.replan_counter = -1;
  EXPECT_THROW(b.restore(bad), std::invalid_argument);
}
