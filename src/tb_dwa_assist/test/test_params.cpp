#include <gtest/gtest.h>

#include <stdexcept>

#include "tb_dwa_assist/params.hpp"

using namespace tb_dwa_assist;

namespace {
std::string errorOf(const std::string& key, const ParamValue& v) {
  ArbiterParams p;
  try {
    setParam(p, key, v);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Params, DefaultsAreTheShippedBurgerSetUp) {
  const ArbiterParams p;
  EXPECT_DOUBLE_EQ(p.takeover_distance, 0.17);
  EXPECT_DOUBLE_EQ(p.dwa.footprint.radius, 0.105);
  EXPECT_DOUBLE_EQ(p.dwa.footprint.sensor_x, -0.032);
  EXPECT_DOUBLE_EQ(p.dwa.footprint.sensor_radius, 0.15);
  EXPECT_DOUBLE_EQ(p.hand_back.margin, 0.05);
  EXPECT_EQ(p.hand_back.scans, 2);
  EXPECT_DOUBLE_EQ(p.dwa.robot.max_v, 0.22);
  EXPECT_DOUBLE_EQ(p.inflation, 0.14);
  EXPECT_NO_THROW(validate(p));
}

TEST(Params, SetsNestedLimitsScalarsStringsAndFlags) {
  ArbiterParams p;
  setParam(p, "planner/max_v", 0.55);
  setParam(p, "robot/max_w", 2);  // an integer where a number is expected is a number
  setParam(p, "c3", 0.5);
  setParam(p, "v_samples", 7);
  setParam(p, "unknown_cells", std::string("occupied"));
  setParam(p, "sync_to_clock", false);
  setParam(p, "map_frame", std::string("world"));
  setParam(p, "release_margin", 0.08);
  setParam(p, "release_scans", 3);
  setParam(p, "max_assist_steps", 0);
  EXPECT_TRUE(p.takeover_to_goal);
  setParam(p, "takeover_target", std::string("away"));
  EXPECT_DOUBLE_EQ(p.dwa.planner.max_v, 0.55);
  EXPECT_DOUBLE_EQ(p.dwa.robot.max_w, 2.0);
  EXPECT_DOUBLE_EQ(p.dwa.c3, 0.5);
  EXPECT_EQ(p.dwa.v_samples, 7);
  EXPECT_EQ(p.unknown_cells, UnknownPolicy::kOccupied);
  EXPECT_FALSE(p.sync_to_clock);
  EXPECT_EQ(p.map_frame, "world");
  EXPECT_DOUBLE_EQ(p.hand_back.margin, 0.08);
  EXPECT_EQ(p.hand_back.scans, 3);
  EXPECT_EQ(p.hand_back.max_steps, 0);
  EXPECT_FALSE(p.takeover_to_goal);
}

TEST(Params, BadKeysTypesAndValuesNameTheKeyExpectedAndGot) {
  EXPECT_NE(errorOf("takover_distance", 0.17).find("unknown parameter 'takover_distance'"), std::string::npos);
  const std::string negative = errorOf("takeover_distance", -0.1);
  EXPECT_NE(negative.find("'takeover_distance'"), std::string::npos) << negative;
  EXPECT_NE(negative.find(">= 0"), std::string::npos) << negative;
  EXPECT_EQ(errorOf("takeover_distance", 0.0), "");  // 0: DQL alone, the arbiter only drives home
  EXPECT_NE(negative.find("-0.1"), std::string::npos) << negative;
  EXPECT_NE(errorOf("c2", std::string("two")).find("got 'two'"), std::string::npos);
  EXPECT_NE(errorOf("v_samples", 2.5).find("an integer >= 1"), std::string::npos);
  EXPECT_NE(errorOf("v_samples", 0).find("got 0"), std::string::npos);
  EXPECT_NE(errorOf("occupied_threshold", 101).find("[1, 100]"), std::string::npos);
  EXPECT_NE(errorOf("unknown_cells", std::string("maybe")).find("'free' or 'occupied'"), std::string::npos);
  EXPECT_NE(errorOf("sync_to_clock", 1).find("true or false"), std::string::npos);
  EXPECT_NE(errorOf("takeover_target", std::string("home")).find("'goal' or 'away', got 'home'"), std::string::npos);
  EXPECT_NE(errorOf("release_scans", 0).find("parameter 'release_scans': expected an integer >= 1, got 0"),
            std::string::npos);
  EXPECT_NE(errorOf("release_margin", -0.05).find("'release_margin': expected a number >= 0"), std::string::npos);
  EXPECT_NE(errorOf("max_assist_steps", -1).find("an integer >= 0"), std::string::npos);
  EXPECT_NE(errorOf("horizon", std::numeric_limits<double>::quiet_NaN()).find("'horizon'"), std::string::npos);
  EXPECT_NE(errorOf("planner/max_v", 0.0).find("'planner/max_v'"), std::string::npos);
}

TEST(Params, ChecksAcrossParameters) {
  ArbiterParams p;
  setParam(p, "robot/min_v", 0.3);
  EXPECT_THROW(validate(p), std::invalid_argument);
  ArbiterParams q;
  setParam(q, "dt", 2.0);
  EXPECT_THROW(validate(q), std::invalid_argument);
}

TEST(Params, EveryNameIsSettable) {
  for (const std::string& key : paramNames()) {
    ArbiterParams p;
    // each kind's default value written back through its name is accepted
    const std::string e1 = errorOf(key, 0.5), e2 = errorOf(key, 50), e3 = errorOf(key, true),
                      e4 = errorOf(key, std::string("free")), e5 = errorOf(key, std::string("goal"));
    EXPECT_TRUE(e1.empty() || e2.empty() || e3.empty() || e4.empty() || e5.empty()) << key;
    EXPECT_EQ(e1.find("unknown parameter"), std::string::npos) << key;
  }
}
