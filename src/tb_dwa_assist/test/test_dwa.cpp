#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tb_dwa_assist/dwa.hpp"
#include "tb_dwa_assist/params.hpp"
#include "tb_dwa_assist/trajectory.hpp"

using namespace tb_dwa_assist;

namespace {
std::vector<Point> wallPoints(double x) {
  std::vector<Point> wall;
  for (double y = -1.5; y <= 1.5; y += 0.01) wall.push_back({x, y});
  return wall;
}
}  // namespace

TEST(Dwa, FacingAWallAt15cmItTurnsInPlaceOrAway) {
  // At rest, 0.15 m from a wall straight ahead, the path leading off to the left: the 17 cm takeover case, where
  // stock ROS DWA cannot rotate from rest (min_vel_trans and the acceleration window leave no in-place turn).
  ObstacleField field({0, 0}, 1.5, 0.01);
  field.addPoints(wallPoints(0.15));
  field.build();
  DwaPlanner dwa{DwaConfig{}};
  const DwaResult r = dwa.plan({0, 0, 0}, {0.0, 0.0}, {0.0, 1.0}, field);
  ASSERT_TRUE(r.found);
  const auto& best = r.candidates[r.best];
  EXPECT_LT(r.cmd.v, 0.05);
  EXPECT_GT(r.cmd.w, 0.3);
  EXPECT_GT(best.gap.min_gap, -1e-9);
}

TEST(Dwa, NoAdmissibleArcHitsAnObstacle) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Point> pts;
    for (int i = 0; i < 60; ++i) {
      Point p{u(rng), u(rng)};
      if (std::hypot(p.x, p.y) > 0.2) pts.push_back(p);
    }
    ObstacleField field({0, 0}, 1.5, 0.01);
    field.addPoints(pts);
    field.build();
    DwaConfig cfg;
    cfg.planner.acc_v = 2.5;
    DwaPlanner dwa{cfg};
    const DwaResult r = dwa.plan({0, 0, 0}, {0.1, 0.0}, {1.0, 1.0}, field);
    for (const auto& c : r.candidates) {
      if (!c.admissible) continue;
      // Exact check against the points: driving one period and braking (v^2 / 2a) never touches one.
      const Trajectory t = simulateArc({0, 0, 0}, c.vel, cfg.horizon, 0.005);
      const double stop = c.vel.v * cfg.period + c.vel.v * c.vel.v / (2.0 * cfg.planner.acc_v);
      double s = 0.0;
      Point prev{0, 0};
      for (const auto& p : t.poses) {
        s += std::hypot(p.x - prev.x, p.y - prev.y);
        prev = {p.x, p.y};
        if (s > stop) break;
        for (const auto& q : pts) ASSERT_GT(std::hypot(p.x - q.x, p.y - q.y), cfg.footprint.radius - 1e-9);
      }
    }
  }
}

TEST(Dwa, DrivesTowardAnOpenTarget) {
  ObstacleField field({0, 0}, 1.5, 0.02);
  field.build();
  DwaPlanner dwa{DwaConfig{}};
  const DwaResult r = dwa.plan({0, 0, 0}, {0.1, 0.0}, {1.0, 0.0}, field);
  ASSERT_TRUE(r.found);
  EXPECT_NEAR(r.cmd.v, 0.2097, 1e-9);  // the Burger's wheels, below its 0.22 m/s max_v
  EXPECT_NEAR(r.cmd.w, 0.0, 0.05);
}

TEST(Dwa, EveryArcItScoresIsOneTheWheelsCanDrive) {
  // Turning hard toward a target behind: without the wheels' limit the best arcs need one wheel above 0.21 m/s.
  ObstacleField field({0, 0}, 1.5, 0.02);
  field.build();
  DwaConfig cfg;
  cfg.planner.max_w = 2.84;
  const DwaResult r = DwaPlanner{cfg}.plan({0, 0, 0}, {0.15, 1.5}, {-1.0, 0.3}, field);
  ASSERT_TRUE(r.found);
  for (const auto& c : r.candidates) EXPECT_TRUE(executable(c.vel, cfg.robot)) << c.vel.v << " " << c.vel.w;
  cfg.robot.max_wheel = 0.0;  // as before: the best arc is one the firmware would bend
  const DwaResult unlimited = DwaPlanner{cfg}.plan({0, 0, 0}, {0.15, 1.5}, {-1.0, 0.3}, field);
  ASSERT_TRUE(unlimited.found);
  EXPECT_FALSE(executable(unlimited.cmd, DwaConfig{}.robot));
}

TEST(Dwa, ParallelToOrApproachingAWallItPicksAnArcThatMovesAway) {
  // The arbiter's planner (LiDAR disc 0.14 m); a wall along x = 0.3 on the right, the target far ahead beside it.
  const DwaConfig cfg = ArbiterParams{}.dwa;
  DwaPlanner dwa{cfg};
  ObstacleField field({0, 0}, 0.8, 0.01);
  field.addPoints(wallPoints(0.3));
  field.build();
  struct Case {
    double yaw, gap;  // heading, and the LiDAR disc's gap as the field reads it (1.4 cells under the truth)
  };
  // parallel to it on the clearance's edge (going straight on is admissible there); heading into it at 23 degrees
  // 2 cm out
  const Case cases[] = {{M_PI / 2, 0.0}, {M_PI / 2 - 0.4, 0.02}};
  for (const Case& k : cases) {
    const Pose2D pose{0.3 - 0.14 - k.gap - 0.014 - 0.032 * std::cos(k.yaw), 0.0, k.yaw};
    const DwaResult r = dwa.plan(pose, {0.15, 0.0}, {0.1, 3.0}, field);
    ASSERT_TRUE(r.found) << k.yaw;
    const auto& best = r.candidates[static_cast<std::size_t>(r.best)];
    // Never toward the wall; approaching it, to the left, off it. (Parallel on the edge, straight on at the wheels'
    // top speed, where no turning arc is executable, scores about as well as the slightly left arcs below it.)
    EXPECT_GE(best.vel.w, 0.0) << k.yaw;
    if (k.yaw != M_PI / 2) EXPECT_GT(best.vel.w, 0.0) << k.yaw;
    const Clearance straight =
        clearanceAlong(simulateArc(pose, {0.15, 0.0}, cfg.horizon, cfg.dt), field, cfg.footprint, cfg.clearance_cap);
    // Never closer by the end of the arc; approaching, farther from it along the whole arc than going straight on.
    EXPECT_LE(arcPose(pose, best.vel, cfg.horizon).x, pose.x + 1e-9) << k.yaw;
    if (k.yaw != M_PI / 2) EXPECT_GT(best.gap.mean_gap, straight.mean_gap + 0.005) << k.yaw;
  }
}
