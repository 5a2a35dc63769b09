#include "polygon_triangulation.hpp"

#include <cmath>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::io::detail {
namespace {

void fan(size_t n, std::vector<std::array<int, 3>>& out) {
  out.clear();
  for (size_t i = 1; i + 1 < n; ++i)
    out.push_back({0, static_cast<int>(i), static_cast<int>(i + 1)});
}

bool inside_triangle(const std::array<double, 2>& p, const std::array<double, 2>& a,
                     const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return orient2d(a, b, p) >= 0 && orient2d(b, c, p) >= 0 && orient2d(c, a, p) >= 0;
}

}  // namespace

bool triangulate_polygon(std::span<const Vec3> corners, std::vector<std::array<int, 3>>& out) {
  const size_t n = corners.size();
  out.clear();
  if (n < 3) return false;
  if (n == 3) {
    out.push_back({0, 1, 2});
    return true;
  }
  // Newell's normal: robust for non-planar and non-convex polygons.
  double nx = 0, ny = 0, nz = 0;
  for (size_t i = 0; i < n; ++i) {
    const Vec3& a = corners[i];
    const Vec3& b = corners[(i + 1) % n];
    nx += (a[1] - b[1]) * (a[2] + b[2]);
    ny += (a[2] - b[2]) * (a[0] + b[0]);
    nz += (a[0] - b[0]) * (a[1] + b[1]);
  }
  const double len = std::sqrt(nx * nx + ny * ny + nz * nz);
  if (!(len > 0)) {
    fan(n, out);
    return false;
  }
  // Project on the plane, dropping the dominant normal axis, keeping orientation CCW.
  const double ax = std::abs(nx), ay = std::abs(ny), az = std::abs(nz);
  const int drop = ax >= ay && ax >= az ? 0 : (ay >= az ? 1 : 2);
  const double sign = (drop == 0 ? nx : drop == 1 ? ny : nz) > 0 ? 1.0 : -1.0;
  std::vector<std::array<double, 2>> p(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec3& c = corners[i];
    if (drop == 0) p[i] = {c[1], c[2]};
    if (drop == 1) p[i] = {c[2], c[0]};
    if (drop == 2) p[i] = {c[0], c[1]};
    p[i][1] *= sign;
  }

  bool convex = true;
  for (size_t i = 0; i < n && convex; ++i) {
    convex = orient2d(p[i], p[(i + 1) % n], p[(i + 2) % n]) >= 0;
  }
  if (convex) {
    fan(n, out);
    return true;
  }

  // Ear clipping, O(n^2): polygons in mesh files have a handful of corners.
  std::vector<int> idx(n);
  for (size_t i = 0; i < n; ++i)
    idx[i] = static_cast<int>(i);
  size_t guard = 0;
  while (idx.size() > 3 && guard < 2 * n * n) {
    ++guard;
    bool clipped = false;
    for (size_t i = 0; i < idx.size(); ++i) {
      const int a = idx[(i + idx.size() - 1) % idx.size()], b = idx[i],
                c = idx[(i + 1) % idx.size()];
      if (orient2d(p[a], p[b], p[c]) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for (int q : idx) {
        if (q != a && q != b && q != c && inside_triangle(p[q], p[a], p[b], p[c])) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      idx.erase(idx.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
      break;
    }
    if (!clipped) break;  // self-intersecting outline: fall back below
  }
  if (idx.size() == 3) {
    out.push_back({idx[0], idx[1], idx[2]});
    return true;
  }
  fan(n, out);
  return false;
}

}  // namespace semanticmesh::io::detail
