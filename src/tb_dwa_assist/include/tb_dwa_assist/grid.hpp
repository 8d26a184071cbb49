// A 0/1 occupancy grid (1 = occupied) with world <-> cell conversion, inflation and a Euclidean distance field.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "tb_dwa_assist/geometry.hpp"

namespace tb_dwa_assist {

enum class UnknownPolicy { kFree, kOccupied };

// The shortest decimal that reads back as `value`, as a double: a float32 field (nav_msgs/MapMetaData's resolution)
// holding 0.05 gives 0.05, not 0.0500000007, the value the map's YAML and every other reader (tb_slam, the in-process
// runs) mean. Cell centres computed with the widened float drift by its rounding, and a tie between two A* paths
// then breaks the other way.
double shortestDecimal(float value);

struct Cell {
  int x = 0;
  int y = 0;
};

class Grid {
 public:
  Grid() = default;
  Grid(int width, int height, double resolution, Point origin);

  // From nav_msgs/OccupancyGrid values (-1 unknown, 0..100); throws std::invalid_argument naming the bad field.
  static Grid fromOccupancy(int width, int height, double resolution, Point origin, const std::vector<int8_t>& data,
                            int occupied_threshold, UnknownPolicy unknown);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  Point origin() const { return origin_; }
  bool empty() const { return cells_.empty(); }

  bool inside(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < width_ && c.y < height_; }
  // Inline: the DWA asks it for every arc sample.
  Cell toCell(Point p) const {
    return {static_cast<int>(std::floor((p.x - origin_.x) / resolution_)),
            static_cast<int>(std::floor((p.y - origin_.y) / resolution_))};
  }
  Point toWorld(Cell c) const;  // cell centre
  bool occupied(Cell c) const { return !inside(c) || cells_[index(c)] != 0; }
  void set(Cell c, bool occupied);

  // Every cell within `radius` of an occupied cell becomes occupied (the robot disc shrunk to a point).
  Grid inflated(double radius) const;
  // Distance (m) from each cell centre to the closest occupied cell centre (exact Euclidean,
  // Felzenszwalb-Huttenlocher).
  std::vector<float> distanceField() const;
  // The same transform in its two passes, for a caller that reads only some rows: the columns' squared distances
  // (cells^2 to the closest occupied cell of the column), then one row of the field from them (on a grid with an
  // occupied cell: anyOccupied()).
  std::vector<double> columnDistances() const;
  bool anyOccupied() const;
  void rowDistances(const std::vector<double>& columns, int y, float* out) const;

 private:
  int index(Cell c) const { return c.y * width_ + c.x; }
  int width_ = 0;
  int height_ = 0;
  double resolution_ = 0.05;
  Point origin_;
  std::vector<uint8_t> cells_;
};

}  // namespace tb_dwa_assist
