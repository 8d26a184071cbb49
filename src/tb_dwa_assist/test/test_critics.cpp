#include <gtest/gtest.h>

#include "tb_dwa_assist/critics.hpp"

using namespace tb_dwa_assist;

namespace {
ObstacleField wallAt(double x) {
  ObstacleField f({0, 0}, 1.5, 0.01);
  std::vector<Point> wall;
  for (double y = -1.4; y <= 1.4; y += 0.005) wall.push_back({x, y});
  f.addPoints(wall);
  f.build();
  return f;
}
}  // namespace

TEST(Critics, HeadingPrefersTheArcEndingTowardTheTarget) {
  const Point target{1.0, 1.0};
  const auto left = simulateArc({0, 0, 0}, {0.2, 0.5}, 1.7, 0.1);
  const auto right = simulateArc({0, 0, 0}, {0.2, -0.5}, 1.7, 0.1);
  EXPECT_GT(headingScore(left, target), headingScore(right, target));
  EXPECT_NEAR(headingScore(simulateArc({0, 0, 0}, {0.2, 0}, 1.0, 0.1), {5, 0}), 1.0, 1e-12);
}

TEST(Critics, ClearancePrefersTheArcAwayFromTheWall) {
  const auto field = wallAt(0.6);
  const auto toward = simulateArc({0, 0, 0}, {0.22, 0.0}, 1.7, 0.1);
  const auto away = simulateArc({0, 0, 0}, {0.22, 1.0}, 1.7, 0.1);
  const Clearance c_toward = clearanceAlong(toward, field, Footprint{}),
                  c_away = clearanceAlong(away, field, Footprint{});
  EXPECT_GT(clearanceScore(c_away, 0.5), clearanceScore(c_toward, 0.5));
  EXPECT_NEAR(c_toward.min_gap, 0.6 - 0.374 - 0.105, 0.02);  // 1.7 s at 0.22 m/s ends 0.374 m ahead
}

TEST(Critics, VelocityPrefersFaster) {
  EXPECT_GT(velocityScore({0.2, 0.0}, 0.22), velocityScore({0.05, 0.0}, 0.22));
  EXPECT_DOUBLE_EQ(velocityScore({0.0, 1.0}, 0.22), 0.0);
}

TEST(Critics, AdmissibleOnlyWhenTheRobotCanStopBeforeContact) {
  const auto field = wallAt(0.3);
  const auto straight = simulateArc({0, 0, 0}, {0.22, 0.0}, 1.7, 0.1);
  const Clearance c = clearanceAlong(straight, field, Footprint{});
  EXPECT_LT(c.distance_to_hit, 0.2);
  EXPECT_TRUE(admissible({0.22, 0.0}, c, 2.5, 0.2));    // 4.4 cm in the period, then brakes in 1 cm
  EXPECT_FALSE(admissible({0.22, 0.0}, c, 0.05, 0.2));  // brakes in 48 cm
  EXPECT_FALSE(admissible({0.22, 0.0}, c, 2.5, 1.0));   // a 1 s period drives 22 cm first
  const Clearance spin = clearanceAlong(simulateArc({0, 0, 0}, {0.0, 1.0}, 1.7, 0.1), field, Footprint{});
  EXPECT_TRUE(admissible({0.0, 1.0}, spin, 2.5, 0.2));
}

TEST(Critics, SensorDiscSwingsWhenTurningInPlace) {
  // Wall 0.16 m behind the centre: the body clears it, but turning brings the off-centre LiDAR within 0.13 m.
  ObstacleField f({0, 0}, 1.5, 0.005);
  std::vector<Point> wall;
  for (double y = -1.4; y <= 1.4; y += 0.002) wall.push_back({-0.16, y});
  f.addPoints(wall);
  f.build();
  const Footprint burger{0.105, -0.032, 0.13};
  EXPECT_GT(gapAt({0, 0, M_PI}, f, burger), 0.0);  // LiDAR on the far side of the centre
  EXPECT_LT(gapAt({0, 0, 0.0}, f, burger), 0.0);   // LiDAR between centre and wall: 0.128 m
  EXPECT_GT(gapAt({0, 0, 0.0}, f, Footprint{}), 0.0);
}

TEST(Critics, ClearanceScoresTheArcsFutureSoMovingAwayScoresHigher) {
  // Parallel to a wall 0.2 m to the left: every arc starts with the same gap, so only the samples ahead can rank
  // them (the smallest gap with the start included scored them all alike).
  ObstacleField f = wallAt(0.2);
  const Footprint body{};
  const Pose2D along{0, 0, M_PI / 2};
  const Clearance away = clearanceAlong(simulateArc(along, {0.2, 0.5}, 1.7, 0.1), f, body, 0.3);
  const Clearance straight = clearanceAlong(simulateArc(along, {0.2, 0.0}, 1.7, 0.1), f, body, 0.3);
  const Clearance toward = clearanceAlong(simulateArc(along, {0.2, -0.5}, 1.7, 0.1), f, body, 0.3);
  EXPECT_GT(clearanceScore(away, 0.3), clearanceScore(straight, 0.3) + 0.05);
  EXPECT_GT(clearanceScore(straight, 0.3), clearanceScore(toward, 0.3) + 0.05);
  EXPECT_NEAR(away.min_gap, straight.min_gap, 0.011);  // what the old score saw
  EXPECT_NEAR(clearanceScore(straight, 0.3), 0.5 + 0.5 * straight.mean_gap / 0.3, 1e-12);
}

TEST(Critics, TouchingArcsThatKeepOrWidenTheGapStayAdmissible) {
  // The body disc touching a wall on its left (gap 0 as the field reads it), facing along it.
  ObstacleField f = wallAt(0.105 + 0.014);
  const Footprint body{};
  const Pose2D along{0, 0, M_PI / 2};
  ASSERT_LE(gapAt(along, f, body), 0.0);
  auto ok = [&](Velocity v) {
    return admissible(v, clearanceAlong(simulateArc(along, v, 1.7, 0.1), f, body), 2.5, 0.2);
  };
  EXPECT_TRUE(ok({0.1, 0.0}));  // sliding along it
  EXPECT_TRUE(ok({0.1, 0.6}));  // turning away from it (left: the wall is on the right)
  // Heading into it by 0.3 rad: setting off toward it, however slowly.
  const Pose2D into{0, 0, M_PI / 2 - 0.3};
  auto ok_into = [&](Velocity v) {
    return admissible(v, clearanceAlong(simulateArc(into, v, 1.7, 0.1), f, body), 2.5, 0.2);
  };
  EXPECT_FALSE(ok_into({0.1, 0.0}));
  EXPECT_FALSE(ok_into({0.01, 0.0}));
  EXPECT_TRUE(ok_into({0.0, 1.0}));  // turning out of it in place first
}
