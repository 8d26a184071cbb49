#include <gtest/gtest.h>

#include <algorithm>

#include "maze.hpp"
#include "tb_dwa_assist/astar.hpp"

using namespace tb_dwa_assist;

TEST(AStar, FindsAPathThroughTheMaze) {
  const Grid inflated = test::mazeGrid().inflated(0.105);
  const auto path = planPath(inflated, {0.0, 0.0}, {3.0, 1.9});
  ASSERT_TRUE(path.has_value());
  for (const auto& p : *path) EXPECT_FALSE(inflated.occupied(inflated.toCell(p)));
  double length = 0.0;
  for (size_t i = 1; i < path->size(); ++i) length += distance((*path)[i - 1], (*path)[i]);
  EXPECT_GT(length, 4.6);  // over wall_a, under wall_b, up the right corridor: ~4.9 m against 3.55 m straight
  EXPECT_LT(length, 6.0);
}

TEST(AStar, NoPathWhenTheGoalIsWalledOff) {
  Grid g = test::mazeGrid();
  test::fillBox(g, {2.725, 1.4, 1.05, 0.05});  // close the right corridor above the router enclosure
  const Grid inflated = g.inflated(0.105);
  EXPECT_FALSE(planPath(inflated, {0.0, 0.0}, {3.0, 1.9}).has_value());
  EXPECT_FALSE(planPath(inflated, {0.0, 0.0}, {9.0, 9.0}).has_value());  // outside the map
}

TEST(AStar, ClearanceCostKeepsToTheMiddleOfTheCorridor) {
  const Grid map = test::mazeGrid();
  const Grid inflated = map.inflated(0.125);
  const auto clearance = map.distanceField();
  const auto path = planPath(inflated, {2.5, 1.9}, {2.5, 0.2}, PathCost{&clearance, 0.35, 5.0});
  ASSERT_TRUE(path.has_value());
  for (const auto& p : *path) {
    if (p.y > 0.7 && p.y < 1.2) EXPECT_NEAR(p.x, 2.54, 0.08);  // between wall_b (2.25) and the router boxes (2.85)
  }
}

TEST(AStar, LookaheadPoint) {
  const std::vector<Point> path{{0, 0}, {0.1, 0}, {0.2, 0}, {0.3, 0}, {0.4, 0}, {0.5, 0}};
  const Point p = lookaheadPoint(path, {0.1, 0.05}, 0.25);
  EXPECT_NEAR(p.x, 0.3, 1e-12);  // the farthest within 0.25 m
  EXPECT_NEAR(lookaheadPoint(path, {0.45, 0}, 1.0).x, 0.5, 1e-12);
}

TEST(AStar, LookaheadNeverCutsTheCornerOfWallB) {
  // Beside wall_b's lower end, the path turns west under it: the chord to a far path point would cross the wall.
  const Grid inflated = test::mazeGrid().inflated(0.125);
  const auto path = planPath(inflated, {2.36, 0.73}, {0.0, 0.0});
  ASSERT_TRUE(path.has_value());
  const Point p = lookaheadPoint(*path, {2.36, 0.73}, 0.4, &inflated);
  EXPECT_TRUE(lineOfSight(inflated, {2.36, 0.73}, p, 0.15));
  EXPECT_GT(p.x, 2.25);  // still on the robot's side of the wall's end
}

TEST(AStar, AStartInsideInflationClimbsOutButNeverCrossesTheWall) {
  const Grid map = test::mazeGrid();
  const Grid inflated = map.inflated(0.14);
  const auto clearance = map.distanceField();
  // Just right of wall_a (x = 1.025), inside the inflation; the goal straight through the wall on the left side.
  const auto path = planPath(inflated, {1.1, 0.3}, {0.8, 0.3}, PathCost{&clearance, 0.35, 5.0});
  ASSERT_TRUE(path.has_value());
  for (const auto& p : *path) EXPECT_FALSE(map.occupied(map.toCell(p))) << p.x << "," << p.y;
  double top = -1e9;
  for (const auto& p : *path) top = std::max(top, p.y);
  EXPECT_GT(top, 1.2);  // around the top of wall_a, not through it
}

TEST(AStar, RemainingLengthFollowsThePathNotTheStraightLine) {
  // From the bottom of the middle corridor home: up beside wall_a, over it, down. The first stretch moves away from
  // (0, 0) but shortens what remains along the path.
  const Grid map = test::mazeGrid();
  const Grid inflated = map.inflated(0.14);
  const auto clearance = map.distanceField();
  const auto path = planPath(inflated, {1.2, 0.0}, {0.0, 0.0}, PathCost{&clearance, 0.35, 5.0});
  ASSERT_TRUE(path.has_value());
  const double at_start = remainingLength(*path, {1.2, 0.0});
  // Half a metre along the path: farther from home in a straight line, half a metre nearer along the path.
  double along = 0.0;
  std::size_t k = 1;
  for (; k < path->size() && along < 0.5; ++k) along += distance((*path)[k - 1], (*path)[k]);
  const Point ahead = (*path)[k - 1];
  EXPECT_GT(distance(ahead, {0.0, 0.0}), distance({1.2, 0.0}, {0.0, 0.0}));
  EXPECT_NEAR(remainingLength(*path, ahead), at_start - along, 0.06);
  EXPECT_NEAR(remainingLength(*path, path->back()), 0.0, 1e-12);
  EXPECT_EQ(remainingLength({}, {1.0, 1.0}), 0.0);
}
