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

TEST(Window, TheWheelsLimitSpeedAndTurnTogether) {
  // The Burger: the OpenCR firmware clamps each wheel to 0.2097 m/s, 0.16 m apart.
  const Limits robot{0.0, 0.22, 2.84, 2.5, 3.2, 0.2097, 0.16};
  const Window w = dynamicWindow({0.2, 0.0}, Limits{0.0, 0.55, 3.0, 2.5, 3.2}, robot, 0.2);
  EXPECT_DOUBLE_EQ(w.v_hi, 0.2097);  // below max_v: straight ahead both wheels are at their limit
  EXPECT_DOUBLE_EQ(topSpeed(robot), 0.2097);
  EXPECT_TRUE(executable({0.15, 0.7}, robot));     // wheels 0.094 and 0.206
  EXPECT_FALSE(executable({0.15, 1.5}, robot));    // the paper's hard turn: the outer wheel would need 0.27
  EXPECT_FALSE(executable({0.0, 2.84}, robot));    // turning in place at max_w: 0.227 per wheel
  EXPECT_TRUE(executable({0.0, 2.62}, robot));     // 0.2096 per wheel
  EXPECT_TRUE(executable({0.15, 1.5}, Limits{}));  // no per-wheel limit: only max_v and max_w
  const Window turn = dynamicWindow({0.0, 2.8}, Limits{0.0, 0.55, 3.0, 2.5, 3.2}, robot, 0.2);
  EXPECT_NEAR(turn.w_hi, 0.2097 / 0.08, 1e-12);  // turning in place, the wheels bind before max_w
}
