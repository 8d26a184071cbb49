// One DWA cycle (20 x 40 samples, 1.7 s horizon) and one A* query on maze_physical at 0.05 m; prints key=value.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "../test/maze.hpp"
#include "tb_dwa_assist/astar.hpp"
#include "tb_dwa_assist/dwa.hpp"

using namespace tb_dwa_assist;
using Clock = std::chrono::steady_clock;

static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int main() {
  const Grid map = test::mazeGrid(0.05);
  const Grid inflated = map.inflated(0.105);
  DwaPlanner dwa{DwaConfig{}};
  const Pose2D pose{0.85, 0.3, 0.2};  // beside wall_a
  std::vector<Point> scan;
  for (int i = 0; i < 360; ++i) {
    const double a = i * M_PI / 180.0;
    scan.push_back({pose.x + 0.15 * std::cos(a) + 0.9, pose.y + 0.9 * std::sin(a)});
  }
  std::vector<double> cycle_ms, astar_ms;
  double sink = 0.0;
  for (int rep = 0; rep < 200; ++rep) {
    const auto t0 = Clock::now();
    ObstacleField field({pose.x, pose.y}, 0.8, 0.01);
    field.addMap(map);
    field.addPoints(scan);
    field.build();
    const DwaResult r = dwa.plan(pose, {0.15, 0.75}, {3.0, 1.9}, field);
    sink += r.cmd.v;
    cycle_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  for (int rep = 0; rep < 50; ++rep) {
    const auto t0 = Clock::now();
    const auto path = planPath(inflated, {0.0, 0.0}, {3.0, 1.9});
    sink += path ? path->size() : 0;
    astar_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::printf("samples=20x40 horizon_s=1.7 map_resolution=0.05 checksum=%.3f\n", sink);
  std::printf("dwa_cycle_ms_median=%.3f astar_ms_median=%.3f\n", median(cycle_ms), median(astar_ms));
  return 0;
}
