#include "tb_dwa_assist/obstacles.hpp"

#include <cmath>

namespace tb_dwa_assist {

ObstacleField::ObstacleField(Point centre, double radius, double resolution)
    : grid_(static_cast<int>(std::ceil(2.0 * radius / resolution)),
            static_cast<int>(std::ceil(2.0 * radius / resolution)), resolution,
            Point{centre.x - radius, centre.y - radius}),
      radius_(radius) {}

void ObstacleField::addMap(const Grid& map) {
  if (map.empty()) return;
  for (int y = 0; y < grid_.height(); ++y) {
    for (int x = 0; x < grid_.width(); ++x) {
      const Cell local{x, y};
      const Cell in_map = map.toCell(grid_.toWorld(local));
      if (map.inside(in_map) && map.occupied(in_map)) {
        grid_.set(local, true);
        any_ = true;
      }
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
  if (any_) dist_ = grid_.distanceField();
}

double ObstacleField::distance(Point p) const {
  if (!any_) return radius_;
  const Cell c = grid_.toCell(p);
  if (!grid_.inside(c)) return radius_;
  // The query point and the obstacle's edge are each up to half a cell diagonal from the cell centres the field
  // measures between: report the conservative (smaller) distance.
  const double d = dist_[c.y * grid_.width() + c.x] - 1.4143 * grid_.resolution();
  return std::max(0.0, std::min(d, radius_));
}

double ObstacleField::raw(Cell c) const {
  if (!grid_.inside(c)) return radius_;
  return dist_[c.y * grid_.width() + c.x];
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
