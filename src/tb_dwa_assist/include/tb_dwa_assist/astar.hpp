// Global planning: A* over the 8-connected inflated grid, and the look-ahead point the DWA steers for.
#pragma once

#include <optional>
#include <vector>

#include "tb_dwa_assist/geometry.hpp"
#include "tb_dwa_assist/grid.hpp"

namespace tb_dwa_assist {

// Cell-centre path from start to goal (both world points), or nullopt when the goal cannot be reached.
// A start inside inflated space is allowed to leave it (the robot may stand close to a wall).
std::optional<std::vector<Point>> planPath(const Grid& inflated, Point start, Point goal);

// The first path point at least `lookahead` from `position`, searching from the path point closest to it;
// the goal when the path ends sooner.
Point lookaheadPoint(const std::vector<Point>& path, Point position, double lookahead);

}  // namespace tb_dwa_assist
