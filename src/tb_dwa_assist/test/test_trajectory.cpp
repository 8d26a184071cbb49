#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tb_dwa_assist/trajectory.hpp"

using namespace tb_dwa_assist;

TEST(Trajectory, ArcsMatchClosedForm) {
  const double v = 0.15, w = 0.75;
  const Trajectory t = simulateArc({0, 0, 0}, {v, w}, 1.7, 0.1);
  ASSERT_EQ(t.poses.size(), 17u);
  for (size_t k = 0; k < t.poses.size(); ++k) {
    const double time = 0.1 * (k + 1), r = v / w;
    EXPECT_NEAR(t.poses[k].x, r * std::sin(w * time), 1e-12);
    EXPECT_NEAR(t.poses[k].y, r * (1 - std::cos(w * time)), 1e-12);
    EXPECT_NEAR(t.poses[k].yaw, w * time, 1e-12);
  }
}

TEST(Trajectory, StraightAndInPlace) {
  const Pose2D p = arcPose({1, 2, M_PI / 2}, {0.2, 0.0}, 1.0);
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, 2.2, 1e-12);
  const Pose2D q = arcPose({1, 2, 0}, {0.0, 1.0}, 0.5);
  EXPECT_DOUBLE_EQ(q.x, 1.0);
  EXPECT_NEAR(q.yaw, 0.5, 1e-12);
}

TEST(Trajectory, OneTurnTableGivesEverySpeedArcPoseExactly) {
  // The planner shares one ArcTurn among the speeds of a turn rate: its arcs must be arcPose's to the bit, or the
  // DWA's choices would move with the optimisation.
  const Pose2D start{0.85, 0.3, 3.0};
  for (const double w : {-1.0, -1e-7, 0.0, 0.4, 2.84}) {
    const ArcTurn turn(start, w, 1.7, 0.1);
    for (const double v : {-0.05, 0.0, 0.07, 0.22}) {
      const Trajectory t = turn.arc(v);
      ASSERT_EQ(t.poses.size(), 17u);
      ASSERT_EQ(t.headings.size(), 17u);
      for (size_t k = 0; k < t.poses.size(); ++k) {
        const Pose2D p = arcPose(start, {v, w}, std::min(0.1 * double(k + 1), 1.7));
        EXPECT_EQ(t.poses[k].x, p.x);
        EXPECT_EQ(t.poses[k].y, p.y);
        EXPECT_EQ(t.poses[k].yaw, p.yaw);
        EXPECT_EQ(t.headings[k].x, std::cos(p.yaw));
        EXPECT_EQ(t.headings[k].y, std::sin(p.yaw));
      }
    }
  }
}
