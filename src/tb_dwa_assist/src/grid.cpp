#include "tb_dwa_assist/grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace tb_dwa_assist {

Grid::Grid(int width, int height, double resolution, Point origin)
    : width_(width), height_(height), resolution_(resolution), origin_(origin) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("grid: width and height must be positive, got " + std::to_string(width) + " x " +
                                std::to_string(height));
  }
  if (!(resolution > 0.0) || !std::isfinite(resolution)) {
    throw std::invalid_argument("grid: resolution must be a positive number, got " + std::to_string(resolution));
  }
  cells_.assign(static_cast<size_t>(width) * height, 0);
}

Grid Grid::fromOccupancy(int width, int height, double resolution, Point origin, const std::vector<int8_t>& data,
                         int occupied_threshold, UnknownPolicy unknown) {
  Grid g(width, height, resolution, origin);
  if (data.size() != static_cast<size_t>(width) * height) {
    throw std::invalid_argument("map: data has " + std::to_string(data.size()) + " cells, expected width x height = " +
                                std::to_string(static_cast<size_t>(width) * height));
  }
  for (size_t i = 0; i < data.size(); ++i) {
    const int v = data[i];
    g.cells_[i] = v < 0 ? (unknown == UnknownPolicy::kOccupied) : (v >= occupied_threshold);
  }
  return g;
}

Cell Grid::toCell(Point p) const {
  return {static_cast<int>(std::floor((p.x - origin_.x) / resolution_)),
          static_cast<int>(std::floor((p.y - origin_.y) / resolution_))};
}

Point Grid::toWorld(Cell c) const {
  return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
}

void Grid::set(Cell c, bool occupied) {
  if (inside(c)) cells_[index(c)] = occupied;
}

std::vector<float> Grid::distanceField() const {
  // Separable exact squared EDT (Felzenszwalb & Huttenlocher 2012): columns, then rows.
  const float inf = 1e20f;
  const int w = width_, h = height_;
  std::vector<float> f(static_cast<size_t>(w) * h);
  for (size_t i = 0; i < f.size(); ++i) f[i] = cells_[i] ? 0.0f : inf;
  const int n_max = std::max(w, h);
  std::vector<float> line(n_max), out(n_max), z(n_max + 1);
  std::vector<int> v(n_max);
  auto transform1d = [&](int n) {
    int k = 0;
    v[0] = 0;
    z[0] = -inf;
    z[1] = inf;
    for (int q = 1; q < n; ++q) {
      float s;
      while (true) {
        const int p = v[k];
        s = ((line[q] + float(q) * q) - (line[p] + float(p) * p)) / (2.0f * (q - p));
        if (s <= z[k] && k > 0) {
          --k;
          continue;
        }
        if (s <= z[k]) {  // k == 0 and the new parabola dominates from -inf
          v[0] = q;
          z[1] = inf;
          k = -1;
        }
        break;
      }
      if (k >= 0) {
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = inf;
      } else {
        k = 0;
      }
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
      while (z[k + 1] < q) ++k;
      const float d = float(q - v[k]);
      out[q] = d * d + line[v[k]];
    }
  };
  for (int x = 0; x < w; ++x) {
    for (int y = 0; y < h; ++y) line[y] = f[y * w + x];
    transform1d(h);
    for (int y = 0; y < h; ++y) f[y * w + x] = out[y];
  }
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) line[x] = f[y * w + x];
    transform1d(w);
    for (int x = 0; x < w; ++x) f[y * w + x] = out[x];
  }
  const bool any = std::any_of(cells_.begin(), cells_.end(), [](uint8_t c) { return c != 0; });
  for (auto& d : f) d = any ? std::sqrt(d) * static_cast<float>(resolution_) : std::numeric_limits<float>::infinity();
  return f;
}

Grid Grid::inflated(double radius) const {
  Grid out = *this;
  const auto dist = distanceField();
  for (size_t i = 0; i < dist.size(); ++i) {
    if (dist[i] <= radius) out.cells_[i] = 1;
  }
  return out;
}

}  // namespace tb_dwa_assist
