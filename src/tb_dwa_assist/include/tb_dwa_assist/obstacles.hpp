// What the DWA avoids: occupied map cells and the current scan's points, as a local distance field around the robot.
#pragma once

#include <vector>

#include "tb_dwa_assist/geometry.hpp"
#include "tb_dwa_assist/grid.hpp"

namespace tb_dwa_assist {

class ObstacleField {
 public:
  // A square window of half-size `radius` centred on `centre`, at `resolution`; built once per control cycle.
  ObstacleField(Point centre, double radius, double resolution);

  void addMap(const Grid& map);  // occupied cells of the (uninflated) map falling in the window
  void addPoints(const std::vector<Point>& points);
  void build();  // compute the distance field; call after adding

  // Distance (m) from p to the closest obstacle; `radius` when none is in the window or p is outside it.
  double distance(Point p) const;
  // Unit vector pointing away from the closest obstacle at p (central differences); zero where the field is flat.
  Point awayFrom(Point p) const;
  double radius() const { return radius_; }

 private:
  double raw(Cell c) const;
  Grid grid_;
  std::vector<float> dist_;
  double radius_;
  bool any_ = false;
};

}  // namespace tb_dwa_assist
