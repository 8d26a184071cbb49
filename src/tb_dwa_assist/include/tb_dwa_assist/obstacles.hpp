// What the DWA avoids: occupied map cells and the current scan's points, as a local distance field around the robot.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "tb_dwa_assist/geometry.hpp"
#include "tb_dwa_assist/grid.hpp"

namespace tb_dwa_assist {

class ObstacleField {
 public:
  // A square window of half-size `radius` centred on `centre`, at `resolution`; built once per control cycle.
  ObstacleField(Point centre, double radius, double resolution);

  // Occupied cells of the (uninflated) map falling in the window, except those with one of `seen` (the scan's
  // returns) in them or in a neighbouring cell: a map cell marks a wall somewhere inside it (up to a cell closer
  // than the wall), the scan marks where it is. The map still counts where the scan has no return (closer than
  // range_min, or hidden).
  void addMap(const Grid& map, const std::vector<Point>& seen = {});
  void addPoints(const std::vector<Point>& points);
  void build();  // compute the distance field; call after adding

  // Distance (m) from p to the closest obstacle; `radius` when none is in the window or p is outside it. Inline: the
  // DWA asks it twice for every arc sample.
  double distance(Point p) const {
    if (!any_) return radius_;
    const Cell c = grid_.toCell(p);
    if (!grid_.inside(c)) return radius_;
    // The query point and the obstacle's edge are each up to half a cell diagonal from the cell centres the field
    // measures between: report the conservative (smaller) distance.
    const double d = row(c.y)[c.x] - 1.4143 * grid_.resolution();
    return std::max(0.0, std::min(d, radius_));
  }
  // Unit vector pointing away from the closest obstacle at p (central differences); zero where the field is flat.
  Point awayFrom(Point p) const;
  double radius() const { return radius_; }
  double resolution() const { return grid_.resolution(); }

 private:
  double raw(Cell c) const;
  // Row y of the distance field, transformed the first time it is read: the arcs reach a fraction of the window's
  // rows, and the rows' envelopes are most of the transform's work.
  const float* row(int y) const {
    float* out = &dist_[static_cast<std::size_t>(y) * grid_.width()];
    if (!row_done_[y]) {
      grid_.rowDistances(columns_, y, out);
      row_done_[y] = 1;
    }
    return out;
  }
  Grid grid_;
  std::vector<double> columns_;      // the transform's column pass (Grid::columnDistances)
  mutable std::vector<float> dist_;  // the field's rows, as they are read
  mutable std::vector<uint8_t> row_done_;
  double radius_;
  bool any_ = false;
};

}  // namespace tb_dwa_assist
