// The node's message translations (ROS-side, no master needed).
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>

#include <stdexcept>

#include "tb_dwa_assist/ros_conversions.hpp"

using namespace tb_dwa_assist;

namespace {

nav_msgs::OccupancyGrid map(float resolution) {
  nav_msgs::OccupancyGrid m;
  m.info.width = 4;
  m.info.height = 2;
  m.info.resolution = resolution;
  m.info.origin.position.x = -0.1;
  m.info.origin.position.y = 0.2;
  m.info.origin.orientation.w = 1.0;
  m.data = {0, 0, 100, 0, -1, 0, 0, 0};
  return m;
}

}  // namespace

TEST(GridOf, TheResolutionTheMapMeansNotItsFloat32) {
  // map_server sends 0.05 as float32 (0.0500000007): cell centres off by its rounding broke A* ties the other way
  // from every other reader of the same map (tb_slam, the in-process runs), and graph runs parted from them.
  const Grid g = gridOf(map(0.05f), ArbiterParams());
  EXPECT_EQ(g.resolution(), 0.05);
  EXPECT_EQ(g.width(), 4);
  EXPECT_EQ(g.height(), 2);
  EXPECT_EQ(g.origin().x, -0.1);
  EXPECT_EQ(g.toCell({-0.1 + 2.5 * 0.05, 0.2 + 0.5 * 0.05}).x, 2);
}

TEST(GridOf, RefusesARotatedOriginAndABadResolution) {
  nav_msgs::OccupancyGrid rotated = map(0.05f);
  rotated.info.origin.orientation.z = 0.7071068;
  rotated.info.origin.orientation.w = 0.7071068;
  EXPECT_THROW(gridOf(rotated, ArbiterParams()), std::invalid_argument);
  EXPECT_THROW(gridOf(map(0.0f), ArbiterParams()), std::invalid_argument);
  EXPECT_THROW(gridOf(map(std::nanf("")), ArbiterParams()), std::invalid_argument);
}
