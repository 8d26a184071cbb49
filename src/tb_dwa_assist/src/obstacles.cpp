#include "tb_dwa_assist/obstacles.hpp"

#include <cmath>
#include <cstdint>

namespace tb_dwa_assist {

ObstacleField::ObstacleField(Point centre, double radius, double resolution)
    : grid_(static_cast<int>(std::ceil(2.0 * radius / resolution)),
            static_cast<int>(std::ceil(2.0 * radius / resolution)), resolution,
            Point{centre.x - radius, centre.y - radius}),
      radius_(radius) {}

void ObstacleField::addMap(const Grid& map, const std::vector<Point>& seen) {
  if (map.empty()) return;
  // The map cells the window covers, with a margin of one, flagged where the scan saw something.
  const Cell lo = map.toCell(grid_.toWorld({0, 0})),
             hi = map.toCell(grid_.toWorld({grid_.width() - 1, grid_.height() - 1}));
  const int w = hi.x - lo.x + 3, h = hi.y - lo.y + 3;
  std::vector<uint8_t> scanned(static_cast<std::size_t>(w) * h, 0);
  for (const auto& p : seen) {
    const Cell c = map.toCell(p);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const int x = c.x + dx - lo.x + 1, y = c.y + dy - lo.y + 1;
        if (x >= 0 && y >= 0 && x < w && y < h) scanned[static_cast<std::size_t>(y) * w + x] = 1;
      }
    }
  }
  // The grids are axis-aligned: a window column maps to one map column, a row to one map row, and consecutive
  // window columns to the same map column (5 of them at 1 cm in a 5 cm map) are one run, decided once per row.
  struct Run {
    int begin, end, map_x;
  };
  std::vector<Run> runs;
  for (int x = 0; x < grid_.width(); ++x) {
    const int mx = map.toCell(grid_.toWorld({x, 0})).x;
    if (runs.empty() || runs.back().map_x != mx) runs.push_back({x, x, mx});
    runs.back().end = x + 1;
  }
  for (int y = 0; y < grid_.height(); ++y) {
    const int my = map.toCell(grid_.toWorld({0, y})).y, sy = my - lo.y + 1;
    for (const Run& run : runs) {
      const Cell in_map{run.map_x, my};
      const int sx = in_map.x - lo.x + 1;
      if (sx >= 0 && sy >= 0 && sx < w && sy < h && scanned[static_cast<std::size_t>(sy) * w + sx]) continue;
      if (!map.inside(in_map) || !map.occupied(in_map)) continue;
      for (int x = run.begin; x < run.end; ++x) grid_.set({x, y}, true);
      any_ = true;
    }
  }
}

void ObstacleField::addPoints(const std::vector<Point>& points) {
  for (const auto& p : points) {
    const Cell c = grid_.toCell(p);
    if (grid_.inside(c)) {
      grid_.set(c, true);
      any_ = true;
    }
  }
}

void ObstacleField::build() {
  if (!any_) return;
  columns_ = grid_.columnDistances();
  dist_.resize(columns_.size());
  row_done_.assign(grid_.height(), 0);
}

double ObstacleField::raw(Cell c) const {
  if (!grid_.inside(c)) return radius_;
  return row(c.y)[c.x];
}

Point ObstacleField::awayFrom(Point p) const {
  if (!any_) return {0.0, 0.0};
  const Cell c = grid_.toCell(p);
  const int k = 2;
  const double gx = raw({c.x + k, c.y}) - raw({c.x - k, c.y});
  const double gy = raw({c.x, c.y + k}) - raw({c.x, c.y - k});
  const double n = std::hypot(gx, gy);
  return n > 1e-12 ? Point{gx / n, gy / n} : Point{0.0, 0.0};
}

}  // namespace tb_dwa_assist
