#include "tb_dwa_assist/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

namespace tb_dwa_assist {

double shortestDecimal(float value) {
  if (!std::isfinite(value)) return value;
  char text[32];
  for (int digits = 1; digits <= 9; ++digits) {  // 9 significant digits always read back as the same float
    std::snprintf(text, sizeof text, "%.*g", digits, static_cast<double>(value));
    if (std::strtof(text, nullptr) == value) return std::strtod(text, nullptr);
  }
  return value;
}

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

Point Grid::toWorld(Cell c) const {
  return {origin_.x + (c.x + 0.5) * resolution_, origin_.y + (c.y + 0.5) * resolution_};
}

void Grid::set(Cell c, bool occupied) {
  if (inside(c)) cells_[index(c)] = occupied;
}

namespace {
// "Far" is a large finite value in double precision, so the parabola intersections stay exact.
constexpr double kFar = 1e12;
}  // namespace

std::vector<double> Grid::columnDistances() const {
  // Separable exact squared EDT (Felzenszwalb & Huttenlocher 2012), columns first: on a 0/1 grid the lower envelope
  // is the squared distance to the nearest occupied cell of the column (the intersections are exact half-integers),
  // so two sweeps give the transform's values exactly. `run` counts the cells since the sweep's last occupied one;
  // the first sweep's counts wait in f for the second's.
  const int w = width_, h = height_;
  std::vector<double> f(static_cast<size_t>(w) * h);
  const int none = std::numeric_limits<int>::max() / 4;
  thread_local std::vector<int> run;
  run.assign(w, none);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      run[x] = cells_[i] ? 0 : (y > 0 ? std::min(none, run[x] + 1) : none);
      f[i] = run[x];
    }
  }
  run.assign(w, none);
  for (int y = h - 1; y >= 0; --y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      run[x] = cells_[i] ? 0 : std::min(none, run[x] + 1);
      const int d = std::min(static_cast<int>(f[i]), run[x]);
      f[i] = d >= none ? kFar : double(d) * d;
    }
  }
  return f;
}

bool Grid::anyOccupied() const {
  return std::any_of(cells_.begin(), cells_.end(), [](uint8_t c) { return c != 0; });
}

void Grid::rowDistances(const std::vector<double>& columns, int y, float* out) const {
  // The row's lower envelope of parabolas over the columns' squared distances.
  const int w = width_;
  thread_local std::vector<double> z;
  thread_local std::vector<int> v;
  z.resize(w + 1);
  v.resize(w);
  const double* line = &columns[static_cast<size_t>(y) * w];
  auto meet = [&](int q, int p) { return ((line[q] + double(q) * q) - (line[p] + double(p) * p)) / (2.0 * (q - p)); };
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < w; ++q) {
    double s = meet(q, v[k]);
    while (s <= z[k]) {
      --k;
      s = meet(q, v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < w; ++q) {
    while (z[k + 1] < q) ++k;
    const double d = double(q - v[k]);
    out[q] = static_cast<float>(std::sqrt(d * d + line[v[k]]) * resolution_);
  }
}

std::vector<float> Grid::distanceField() const {
  std::vector<float> dist(static_cast<size_t>(width_) * height_, std::numeric_limits<float>::infinity());
  if (!anyOccupied()) return dist;
  const std::vector<double> columns = columnDistances();
  for (int y = 0; y < height_; ++y) rowDistances(columns, y, &dist[static_cast<size_t>(y) * width_]);
  return dist;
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
