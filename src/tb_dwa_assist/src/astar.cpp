#include "tb_dwa_assist/astar.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

namespace tb_dwa_assist {

std::optional<std::vector<Point>> planPath(const Grid& grid, Point start_w, Point goal_w, PathCost cost) {
  const Cell start = grid.toCell(start_w), goal = grid.toCell(goal_w);
  if (!grid.inside(start) || !grid.inside(goal) || grid.occupied(goal)) return std::nullopt;
  const int w = grid.width(), h = grid.height();
  auto id = [w](Cell c) { return c.y * w + c.x; };
  auto octile = [](Cell a, Cell b) {
    const double dx = std::abs(a.x - b.x), dy = std::abs(a.y - b.y);
    return std::max(dx, dy) + (M_SQRT2 - 1.0) * std::min(dx, dy);
  };
  std::vector<double> g(static_cast<size_t>(w) * h, std::numeric_limits<double>::infinity());
  std::vector<int> parent(g.size(), -1);
  std::vector<uint8_t> closed(g.size(), 0);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  g[id(start)] = 0.0;
  open.push({octile(start, goal), id(start)});
  const bool start_blocked = grid.occupied(start);
  while (!open.empty()) {
    const int cur = open.top().second;
    open.pop();
    if (closed[cur]) continue;
    closed[cur] = 1;
    const Cell c{cur % w, cur / w};
    if (cur == id(goal)) break;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const Cell n{c.x + dx, c.y + dy};
        if (!grid.inside(n)) continue;
        // A robot close to a wall starts in inflated space: from there it may only climb out, into cells at least as
        // far from the wall (by the raw map's clearance), never into the wall itself.
        bool leaving = false;
        if (start_blocked && grid.occupied(c) && cost.clearance) {
          const float here = (*cost.clearance)[cur], there = (*cost.clearance)[id(n)];
          leaving = there > 0.0f && there >= here - 1e-6f;
        }
        if (grid.occupied(n) && !leaving) continue;
        if (dx != 0 && dy != 0 && (grid.occupied({c.x + dx, c.y}) || grid.occupied({c.x, c.y + dy})) && !leaving) {
          continue;  // no corner cutting between two blocked cells
        }
        const int nid = id(n);
        double step = (dx != 0 && dy != 0) ? M_SQRT2 : 1.0;
        if (cost.clearance) step *= 1.0 + cost.weight * std::max(0.0, 1.0 - (*cost.clearance)[nid] / cost.radius);
        if (g[cur] + step < g[nid]) {
          g[nid] = g[cur] + step;
          parent[nid] = cur;
          open.push({g[nid] + octile(n, goal), nid});
        }
      }
    }
  }
  if (!closed[id(goal)]) return std::nullopt;
  std::vector<Point> path;
  for (int cur = id(goal); cur != -1; cur = parent[cur]) path.push_back(grid.toWorld({cur % w, cur / w}));
  std::reverse(path.begin(), path.end());
  path.back() = goal_w;
  return path;
}

bool lineOfSight(const Grid& grid, Point a, Point b, double skip) {
  const double length = distance(a, b);
  const double step = grid.resolution() / 2.0;
  for (double s = 0.0; s <= length; s += step) {
    if (s < skip) continue;
    const double t = length > 0 ? s / length : 0.0;
    if (grid.occupied(grid.toCell({a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)}))) return false;
  }
  return true;
}

namespace {

size_t closestIndex(const std::vector<Point>& path, Point position) {
  size_t closest = 0;
  double best = 1e18;
  for (size_t i = 0; i < path.size(); ++i) {
    const double d = distance(path[i], position);
    if (d < best) {
      best = d;
      closest = i;
    }
  }
  return closest;
}

}  // namespace

double remainingLength(const std::vector<Point>& path, Point position) {
  if (path.empty()) return 0.0;
  const size_t closest = closestIndex(path, position);
  double length = distance(position, path[closest]);
  for (size_t i = closest + 1; i < path.size(); ++i) length += distance(path[i - 1], path[i]);
  return length;
}

Point lookaheadPoint(const std::vector<Point>& path, Point position, double lookahead, const Grid* inflated,
                     double start_clearance) {
  if (path.empty()) return position;
  const size_t closest = closestIndex(path, position);
  size_t chosen = std::min(closest + 1, path.size() - 1);
  for (size_t i = closest; i < path.size(); ++i) {
    if (distance(path[i], position) > lookahead) break;
    if (inflated && !lineOfSight(*inflated, position, path[i], start_clearance)) break;
    chosen = i;
  }
  return path[chosen];
}

}  // namespace tb_dwa_assist
