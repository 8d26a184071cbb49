#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "maze.hpp"
#include "tb_dwa_assist/arbitration.hpp"

using namespace tb_dwa_assist;
using test::wallAhead;
using test::WallScan;

TEST(Hold, TheEstopHoldsStillUntilReleasedAndOutranksTeleop) {
  Overrides o;
  EXPECT_FALSE(holdOf(o, 2.0).has_value());
  o.estop = true;
  o.teleop = Velocity{0.1, 0.5};
  const auto stop = holdOf(o, 2.0);
  ASSERT_TRUE(stop.has_value());
  EXPECT_EQ(stop->cmd.v, 0.0);
  EXPECT_EQ(stop->cmd.w, 0.0);
  EXPECT_NE(stop->reason.find("e-stop"), std::string::npos) << stop->reason;
  o.estop = false;
  o.teleop_age = 0.5;
  const auto teleop = holdOf(o, 2.0);
  ASSERT_TRUE(teleop.has_value());
  EXPECT_EQ(teleop->cmd.v, 0.1);
  EXPECT_EQ(teleop->cmd.w, 0.5);
  EXPECT_NE(teleop->reason.find("1.5 s more"), std::string::npos) << teleop->reason;
  o.teleop_age = 2.1;  // its time is up: the DQN again
  EXPECT_FALSE(holdOf(o, 2.0).has_value());
  o.teleop = Velocity{std::numeric_limits<double>::quiet_NaN(), 0.0};
  o.teleop_age = 0.0;
  const auto bad = holdOf(o, 2.0);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->cmd.v, 0.0);
}

TEST(Hold, AHeldDecisionComesBeforeStaleSensorsAndTheTakeoverAndCountsForNoOne) {
  Arbitration a{ArbiterParams{}};
  const WallScan near = wallAhead(0.16);
  ArbiterInput in;
  in.scan = near.view();
  in.pose = Pose2D{0.0, 0.0, 0.0};
  in.stale = "no /scan younger than 0.5 s";
  in.hold = Hold{"held: e-stop pressed", {}};
  const Decision d = a.decide(in, {0.15, 0.0});
  EXPECT_EQ(d.controller, Controller::kHeld);
  EXPECT_EQ(d.reason, "held: e-stop pressed");
  EXPECT_EQ(d.cmd.v, 0.0);
  EXPECT_EQ(std::string(controllerName(d.controller)), "held");
  EXPECT_EQ(a.takeover().takeovers(), 0u);  // 0.16 m, but no takeover while held
  EXPECT_EQ(a.dqnSteps() + a.dwaSteps(), 0u);
}

TEST(Hold, ADriveHomeWaitsWhileHeldAndIsNotJudged) {
  Arbitration a{ArbiterParams{}};
  const WallScan far = wallAhead(1.0);
  DriveHome home = a.startDriveHome({2.0, 0.0}, 0.0, 0.0);
  ArbiterInput in;
  in.scan = far.view();
  in.pose = Pose2D{0.0, 0.0, 0.0};
  in.hold = Hold{"held: teleop drives", {0.05, 0.2}};
  DriveHomeStep step;
  step.pose = in.pose;
  step.fresh = true;
  step.elapsed = 1e6;  // long past the timeout: a held drive is not judged
  const DriveHomeDecision d = a.driveHomeStep(home, step, in);
  EXPECT_EQ(d.outcome, DriveHomeOutcome::kContinue);
  EXPECT_EQ(d.decision.controller, Controller::kHeld);
  EXPECT_EQ(d.decision.cmd.w, 0.2);
  step.preempt_requested = true;  // a cancel still ends it
  EXPECT_EQ(a.driveHomeStep(home, step, in).outcome, DriveHomeOutcome::kPreempted);
}
