// Global planning: A* over the 8-connected inflated grid, and the look-ahead point the DWA steers for.
#pragma once

#include <optional>
#include <vector>

#include "tb_dwa_assist/geometry.hpp"
#include "tb_dwa_assist/grid.hpp"

namespace tb_dwa_assist {

// Cell-centre path from start to goal (both world points), or nullopt when the goal cannot be reached.
// A start inside inflated space is allowed to leave it (the robot may stand close to a wall).
// With `clearance` (the uninflated map's distance field, Grid::distanceField), each step costs
// 1 + weight * max(0, 1 - d / radius) times its length, so paths keep to the middle of corridors as navfn's
// inflation costs make them, instead of grazing the inflated boundary.
struct PathCost {
  const std::vector<float>* clearance = nullptr;
  double radius = 0.35;
  double weight = 5.0;
};
std::optional<std::vector<Point>> planPath(const Grid& inflated, Point start, Point goal, PathCost cost = {});

// The path point the DWA steers for: the farthest one, from the path point closest to `position` on, that is within
// `lookahead` and in straight-line sight of the robot through the inflated grid (so the chord never cuts a corner
// the robot cannot pass). Cells within `start_clearance` of the robot are ignored by the sight line, since a robot
// close to a wall stands in inflated space. The goal when the path ends sooner; no grid: no sight check.
Point lookaheadPoint(const std::vector<Point>& path, Point position, double lookahead, const Grid* inflated = nullptr,
                     double start_clearance = 0.15);

// How far the robot still has to go along `path`: to the path point closest to `position`, then along the path to
// its end. In a maze the right way often leads away from the goal first, which the straight line counts as loss.
double remainingLength(const std::vector<Point>& path, Point position);

// True when the segment a-b crosses no occupied cell of `grid` farther than `skip` from a.
bool lineOfSight(const Grid& grid, Point a, Point b, double skip);

}  // namespace tb_dwa_assist
