#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "tb_dwa_assist/grid.hpp"
#include "tb_dwa_assist/obstacles.hpp"
#include "tb_dwa_assist/stuck.hpp"

using namespace tb_dwa_assist;

TEST(Grid, ShortestDecimalOfAFloat32) {
  EXPECT_EQ(shortestDecimal(0.05f), 0.05);  // not 0.0500000007, the float widened
  EXPECT_EQ(shortestDecimal(0.025f), 0.025);
  EXPECT_EQ(shortestDecimal(0.1f), 0.1);
  EXPECT_EQ(shortestDecimal(1.0f), 1.0);
  EXPECT_EQ(shortestDecimal(1.0f / 3.0f), 0.33333334);
  EXPECT_NE(static_cast<double>(0.05f), 0.05);
  // Whatever the value, the decimal reads back as the same float, and no shorter one does.
  for (float v : {0.05f, 0.0125f, 3.14159274f, 1e-7f, 123456.789f, 7.5e8f, 0.3f}) {
    const double d = shortestDecimal(v);
    EXPECT_EQ(static_cast<float>(d), v) << v;
    EXPECT_LE(std::abs(d - static_cast<double>(v)), std::abs(static_cast<double>(v)) * 1e-7) << v;
  }
  EXPECT_TRUE(std::isnan(shortestDecimal(std::nanf(""))));
  EXPECT_EQ(shortestDecimal(INFINITY), INFINITY);
}

TEST(Grid, FromOccupancyAndUnknownPolicy) {
  const std::vector<int8_t> data{0, 100, -1, 50};
  const Grid free_unknown = Grid::fromOccupancy(2, 2, 0.1, {0, 0}, data, 65, UnknownPolicy::kFree);
  EXPECT_FALSE(free_unknown.occupied({0, 0}));
  EXPECT_TRUE(free_unknown.occupied({1, 0}));
  EXPECT_FALSE(free_unknown.occupied({0, 1}));
  EXPECT_FALSE(free_unknown.occupied({1, 1}));
  EXPECT_TRUE(Grid::fromOccupancy(2, 2, 0.1, {0, 0}, data, 65, UnknownPolicy::kOccupied).occupied({0, 1}));
}

TEST(Grid, BadMapsAreClearErrors) {
  EXPECT_THROW(Grid::fromOccupancy(2, 2, 0.0, {0, 0}, {0, 0, 0, 0}, 65, UnknownPolicy::kFree), std::invalid_argument);
  try {
    Grid::fromOccupancy(3, 2, 0.05, {0, 0}, {0, 0, 0}, 65, UnknownPolicy::kFree);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 cells, expected width x height = 6"), std::string::npos);
  }
}

TEST(Grid, DistanceFieldIsEuclidean) {
  Grid g(50, 50, 0.1, {0, 0});
  g.set({10, 10}, true);
  const auto d = g.distanceField();
  EXPECT_NEAR(d[10 * 50 + 13], 0.3, 1e-6);
  EXPECT_NEAR(d[14 * 50 + 13], 0.5, 1e-6);  // 3-4-5
  // Exactly the brute-force value (the squared distances are integers), on a cluttered grid and on one whose columns
  // are mostly empty (the column pass then has nothing to measure from).
  Grid cluttered(40, 30, 0.05, {0, 0});
  for (int i = 0; i < 40; ++i) cluttered.set({(i * 7) % 40, (i * 11) % 30}, true);
  for (int x = 0; x < 40; ++x) cluttered.set({x, 0}, true);
  Grid sparse(37, 23, 0.05, {0, 0});
  sparse.set({3, 20}, true);
  sparse.set({30, 2}, true);
  for (const Grid* r : {&cluttered, &sparse}) {
    const auto dr = r->distanceField();
    const int w = r->width(), h = r->height();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        int best = 1 << 30;
        for (int yy = 0; yy < h; ++yy)
          for (int xx = 0; xx < w; ++xx)
            if (r->occupied({xx, yy})) best = std::min(best, (x - xx) * (x - xx) + (y - yy) * (y - yy));
        ASSERT_EQ(dr[y * w + x], static_cast<float>(std::sqrt(double(best)) * 0.05)) << x << "," << y;
      }
    }
  }
  const Grid inflated = g.inflated(0.25);
  EXPECT_TRUE(inflated.occupied({12, 11}));
  EXPECT_FALSE(inflated.occupied({13, 10}));
}

TEST(ObstacleField, PointsAndMapAreConservative) {
  ObstacleField f({0, 0}, 1.0, 0.02);
  f.addPoints({{0.5, 0.0}});
  f.build();
  EXPECT_LE(f.distance({0.0, 0.0}), 0.5);
  EXPECT_GT(f.distance({0.0, 0.0}), 0.47);
  EXPECT_DOUBLE_EQ(f.distance({5.0, 5.0}), 1.0);
}

TEST(ObstacleField, RowsTransformedAsTheyAreReadGiveTheWholeTransformsValues) {
  // The field transforms a row the first time it is read, in any order: every cell, read from the bottom row up and
  // from the top row down, is the full transform's value (conservative offset and cap applied).
  const double radius = 0.4, res = 0.01;
  std::vector<Point> points;
  for (int i = 0; i < 60; ++i) points.push_back({-0.35 + 0.0117 * i, 0.25 * std::sin(0.3 * i)});
  Grid reference(80, 80, res, {-radius, -radius});
  for (const Point& p : points) reference.set(reference.toCell(p), true);
  const std::vector<float> full = reference.distanceField();
  for (const bool upward : {true, false}) {
    ObstacleField f({0, 0}, radius, res);
    f.addPoints(points);
    f.build();
    for (int k = 0; k < 80; ++k) {
      const int y = upward ? k : 79 - k;
      for (int x = 0; x < 80; ++x) {
        const Point at = reference.toWorld({x, y});
        const double expected = std::max(0.0, std::min(full[y * 80 + x] - 1.4143 * res, radius));
        ASSERT_EQ(f.distance(at), expected) << x << "," << y;
      }
    }
  }
}

TEST(ObstacleField, TheScanReplacesMapCellsWhereItHasReturns) {
  // A map wall along the cells x in [0.2, 0.25): the true face at 0.23, which the map can only place at 0.2.
  Grid map(20, 20, 0.05, {-0.5, -0.5});
  for (int y = 0; y < 20; ++y) map.set({14, y}, true);
  std::vector<Point> face;
  for (double y = -0.3; y <= 0.3; y += 0.01) face.push_back({0.23, y});
  ObstacleField seen({0, 0}, 0.4, 0.01), blind({0, 0}, 0.4, 0.01);
  seen.addMap(map, face);
  seen.addPoints(face);
  seen.build();
  blind.addMap(map);
  blind.build();
  EXPECT_NEAR(seen.distance({0.0, 0.0}), 0.23, 0.015);                         // where the scan sees the wall
  EXPECT_NEAR(blind.distance({0.0, 0.0}), 0.20, 0.015);                        // the map's cell edge, without a scan
  EXPECT_NEAR(seen.distance({0.0, 0.38}), blind.distance({0.0, 0.38}), 1e-9);  // no return there: the map counts
}

TEST(Stuck, DetectsNoProgressAndRecoversTowardFreeSpace) {
  StuckDetector s(3.0, 0.05);
  EXPECT_FALSE(s.update(0.0, 1.0));
  EXPECT_FALSE(s.update(2.0, 0.99));
  EXPECT_TRUE(s.update(3.1, 0.98));
  EXPECT_FALSE(s.update(3.2, 0.9));  // progress resets the clock
  double ranges[360];
  for (double& r : ranges) r = 0.3;
  ranges[270] = 0.0;  // no return on the right: free
  const Velocity v = recoveryCommand(ranges, 360, 0.0, 2 * M_PI / 360, 1.0);
  EXPECT_EQ(v.v, 0.0);
  EXPECT_LT(v.w, 0.0);
}

TEST(Stuck, BacksOutOfTheClearanceOnlyWhenThatFreesTheRobot) {
  // A wall 0.12 m ahead of the LiDAR: inside the 0.135 m sensor clearance, nothing forward is admissible.
  const Footprint burger{0.105, -0.032, 0.135};
  auto wall = [](double x) {
    ObstacleField f({0, 0}, 1.0, 0.005);
    std::vector<Point> pts;
    for (double y = -0.9; y <= 0.9; y += 0.002) pts.push_back({x, y});
    f.addPoints(pts);
    f.build();
    return f;
  };
  const auto ahead = wall(-0.032 + 0.12);
  const auto back = backUpCommand({0, 0, 0}, ahead, burger, 0.05, 0.4, 0.1);
  ASSERT_TRUE(back.has_value());
  EXPECT_DOUBLE_EQ(back->v, -0.05);
  EXPECT_DOUBLE_EQ(back->w, 0.0);
  // The same wall behind: reversing drives into it.
  EXPECT_FALSE(backUpCommand({0, 0, 0}, wall(-0.032 - 0.12), burger, 0.05, 0.4, 0.1).has_value());
  // Clear of everything: no reason to reverse; speed 0 disables it.
  EXPECT_FALSE(backUpCommand({0, 0, 0}, wall(0.6), burger, 0.05, 0.4, 0.1).has_value());
  EXPECT_FALSE(backUpCommand({0, 0, 0}, ahead, burger, 0.0, 0.4, 0.1).has_value());
  // Once started, it goes on while the gap is within `below` of the clearance; beside the wall, never.
  const auto just_out = wall(-0.032 + 0.135 + 0.014 + 0.01);
  EXPECT_FALSE(backUpCommand({0, 0, 0}, just_out, burger, 0.05, 0.4, 0.1).has_value());
  EXPECT_TRUE(backUpCommand({0, 0, 0}, just_out, burger, 0.05, 0.4, 0.1, 0.02).has_value());
  EXPECT_FALSE(backUpCommand({0, 0, M_PI / 2}, ahead, burger, 0.05, 0.4, 0.1).has_value());
}
