#include "plane2d.hpp"

#include <algorithm>
#include <cmath>

#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::fusion::detail {
namespace {
constexpr double kEps = 1e-9;
}  // namespace

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

std::array<double, 3> barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
  const double area = cross(a, b, c);
  return {cross(p, b, c) / area, cross(a, p, c) / area, cross(a, b, p) / area};
}

bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b) {
  const double d1 = cross(a, b, p), d2 = cross(a, b, q), d3 = cross(p, q, a), d4 = cross(p, q, b);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

bool inside_polygon(const std::vector<Vec2>& poly, const Vec2& p) {
  return ring_contains(poly, p);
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

double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  const double t =
      l2 > 0 ? std::clamp(((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2, 0.0, 1.0) : 0.0;
  return std::hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy);
}

double mean_edge(const std::vector<Vec2>& polygon) {
  double perimeter = 0;
  for (size_t k = 0; k < polygon.size(); ++k) {
    const Vec2 &a = polygon[k], &b = polygon[(k + 1) % polygon.size()];
    perimeter += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  return perimeter / static_cast<double>(std::max<size_t>(polygon.size(), 1));
}

}  // namespace semanticmesh::fusion::detail
