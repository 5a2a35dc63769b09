#include "plane2d.hpp"

#include <algorithm>
#include <cmath>

#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion::detail {
namespace {
constexpr double kEps = 1e-9;
}  // namespace

std::array<double, 3> barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double area = orient2d(a, b, c);
  return {orient2d(p, b, c) / area, orient2d(a, p, c) / area, orient2d(a, b, p) / area};
}

bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const double d1 = orient2d(a, b, p), d2 = orient2d(a, b, q), d3 = orient2d(p, q, a),
               d4 = orient2d(p, q, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

double rim_parameter(const std::vector<Vec2>& rim, const Vec2& p) {
  for (size_t k = 0; k < rim.size(); ++k) {
    const Vec2& a = rim[k];
    const Vec2& b = rim[(k + 1) % rim.size()];
    const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
    if (len2 == 0) continue;
    const double t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2;
    if (t < -kEps || t > 1 + kEps) continue;
    const double ex = p[0] - a[0] - t * dx, ey = p[1] - a[1] - t * dy;
    if (ex * ex + ey * ey <= kEps * kEps * std::max(1.0, len2))
      return static_cast<double>(k) + std::clamp(t, 0.0, 1.0);
  }
  return -1;
}

double mean_edge(const std::vector<Vec2>& polygon) {
  double perimeter = 0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 &a = polygon[k], &b = polygon[(k + 1) % polygon.size()];
    perimeter += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  return perimeter / static_cast<double>(std::max<size_t>(polygon.size(), 1));
}

double upper_median(std::vector<double>& values, double if_empty) {
  if (values.empty()) return if_empty;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

Grid2::Grid2(double cell) : cell_(cell > 0 && std::isfinite(cell) ? cell : 1.0) {}

int64_t Grid2::at(double v) const {
  // Clamped: a far-off or infinite coordinate still lands in a cell.
  return static_cast<int64_t>(std::clamp(std::floor(v / cell_), -1e6, 1e6));
}

uint64_t Grid2::key(int64_t x, int64_t y) {
  return (static_cast<uint64_t>(x + (int64_t{1} << 31)) << 32) |
         (static_cast<uint64_t>(y + (int64_t{1} << 31)) & 0xFFFFFFFFull);
}

void Grid2::insert(int32_t id, const Vec2& lo, const Vec2& hi) {
  if (!std::isfinite(lo[0]) || !std::isfinite(lo[1]) || !std::isfinite(hi[0]) ||
      !std::isfinite(hi[1]))
    return;
  const int64_t x1 = at(hi[0]), y1 = at(hi[1]);
  // A box spanning very many cells is rare (a huge face): cap the work, it still lands
  // in every cell it covers up to the cap in each direction.
  for (int64_t x = at(lo[0]); x <= x1 && x - at(lo[0]) < 4096; ++x) {
    for (int64_t y = at(lo[1]); y <= y1 && y - at(lo[1]) < 4096; ++y)
      cells_[key(x, y)].push_back(id);
  }
}

std::vector<int32_t> Grid2::query(const Vec2& lo, const Vec2& hi) const {
  std::vector<int32_t> out;
  visit(lo, hi, [&](int32_t id) { out.push_back(id); });
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::pair<Vec2, Vec2> bounds(std::initializer_list<Vec2> points) {
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const Vec2& p : points) {
    lo = {std::min(lo[0], p[0]), std::min(lo[1], p[1])};
    hi = {std::max(hi[0], p[0]), std::max(hi[1], p[1])};
  }
  return {lo, hi};
}

}  // namespace semanticmesh::fusion::detail
