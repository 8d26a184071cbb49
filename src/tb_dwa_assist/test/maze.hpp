// Test fixtures: maze_physical (src/tb_stage_sim/worlds/maze_physical.yaml) rasterised for the planner tests, and
// LDS-01 scans.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "tb_dwa_assist/arbiter.hpp"
#include "tb_dwa_assist/grid.hpp"

namespace tb_dwa_assist::test {

struct Box {
  double cx, cy, sx, sy;
};

// The outer walls as 5 cm boxes outside the bounds, the interior walls, the router enclosure and, as its bounding
// box, the parked robot (a 0.105 m circle at (1.6, 1.75) in the world).
inline const std::vector<Box>& mazeBoxes() {
  static const std::vector<Box> boxes = {
      {1.35, -0.525, 3.9, 0.05}, {1.35, 2.275, 3.9, 0.05}, {-0.525, 0.875, 0.05, 2.9}, {3.275, 0.875, 0.05, 2.9},
      {1.0, 0.35, 0.05, 1.7},    {2.2, 1.425, 0.05, 1.65}, {3.15, 0.9, 0.15, 0.25},    {2.9, 0.9, 0.1, 0.6},
      {3.1, 1.25, 0.3, 0.1},     {3.1, 0.55, 0.3, 0.1},    {1.6, 1.75, 0.21, 0.21},
  };
  return boxes;
}

inline void fillBox(Grid& g, const Box& b) {
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const Point p = g.toWorld({x, y});
      if (std::abs(p.x - b.cx) <= b.sx / 2 + 1e-9 && std::abs(p.y - b.cy) <= b.sy / 2 + 1e-9) g.set({x, y}, true);
    }
  }
}

inline Grid mazeGrid(double resolution = 0.05) {
  Grid g(static_cast<int>(std::round(3.85 / resolution)), static_cast<int>(std::round(2.85 / resolution)), resolution,
         {-0.55, -0.55});
  for (const auto& b : mazeBoxes()) fillBox(g, b);
  return g;
}

// 360 ranges in the LDS-01's layout (hls_lfcd_lds_driver: 1° from 0 rad, 0.12–3.5 m), as a ScanView over them.
inline ScanView lds01View(const std::vector<float>& ranges) {
  ScanView v;
  v.ranges = ranges.data();
  v.count = ranges.size();
  v.angle_min = 0.0;
  v.angle_increment = 2 * M_PI / 360;
  v.range_min = 0.12;
  v.range_max = 3.5;
  return v;
}

// A 360-beam scan of a straight wall `d` metres ahead of the LiDAR (facing +x), nothing elsewhere (range_max).
struct WallScan {
  std::vector<float> ranges;
  ScanView view() const { return lds01View(ranges); }
};

inline WallScan wallAhead(double d) {
  WallScan s;
  for (int i = 0; i < 360; ++i) {
    const double a = i * 2 * M_PI / 360;
    const double c = std::cos(a);
    s.ranges.push_back(c > 0.05 ? static_cast<float>(std::min(3.5, d / c)) : 3.5f);
  }
  return s;
}

}  // namespace tb_dwa_assist::test
