#include <gtest/gtest.h>

#include "tb_dwa_assist/window.hpp"

using namespace tb_dwa_assist;

TEST(Window, RespectsVelocityAndAccelerationLimits) {
  const Limits planner{0.0, 0.55, 1.0, 2.5, 3.2};
  const Limits robot{0.0, 0.22, 2.84, 2.5, 3.2};
  const Window w = dynamicWindow({0.15, 0.0}, planner, robot, 0.2);
  EXPECT_DOUBLE_EQ(w.v_lo, 0.0);    // 0.15 - 2.5 * 0.2 < 0: floored at min_v
  EXPECT_DOUBLE_EQ(w.v_hi, 0.22);   // the Burger, not the paper's 0.55
  EXPECT_DOUBLE_EQ(w.w_lo, -0.64);  // 3.2 rad/s^2 * 0.2 s
  EXPECT_DOUBLE_EQ(w.w_hi, 0.64);
  for (const auto& s : sampleWindow(w, 20, 40)) {
    EXPECT_GE(s.v, w.v_lo);
    EXPECT_LE(s.v, w.v_hi);
    EXPECT_GE(s.w, w.w_lo);
    EXPECT_LE(s.w, w.w_hi);
  }
}

TEST(Window, DqnTurnRateAbovePlannerLimitStillGivesAWindow) {
  const Window w = dynamicWindow({0.15, 1.5}, Limits{}, Limits{0.0, 0.22, 2.84, 2.5, 3.2}, 0.2);
  EXPECT_LE(w.w_lo, w.w_hi);
  EXPECT_DOUBLE_EQ(w.w_hi, 1.0);
  EXPECT_NEAR(w.w_lo, 1.0 - 0.64, 1e-12);
}

TEST(Window, SamplesIncludeCornersAndStandingStill) {
  const auto samples = sampleWindow({0.0, 0.22, -0.64, 0.64}, 20, 40);
  EXPECT_EQ(samples.size(), 20u * 41u);  // w = 0 added to the 40 ω samples
  bool rest_turn = false;
  for (const auto& s : samples) rest_turn |= s.v == 0.0 && s.w != 0.0;
  EXPECT_TRUE(rest_turn);
}
