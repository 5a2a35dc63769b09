#pragma once
// Small 2D geometry on the parameter plane u (internal to fusion): orientation,
// barycentric coordinates, crossings and places along a closed polyline (the rim).

#include <array>
#include <cstdint>
#include <initializer_list>
#include <unordered_map>
#include <utility>
#include <vector>

#include "semanticmesh/core/footprint.hpp"  // ring_contains
#include "semanticmesh/core/vec.hpp"
#include "semanticmesh/core/vec_math.hpp"  // orient2d, segment_distance

namespace semanticmesh::fusion::detail {

// Barycentric coordinates of p in triangle abc.
std::array<double, 3> barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c);
// Whether segments pq and ab cross properly.
bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b);
// Position of p along the closed polyline `rim` as k + t when it lies on edge k (within
// 1e-9 relative), or -1.
double rim_parameter(const std::vector<Vec2>& rim, const Vec2& p);
// Mean edge length of a closed polygon.
double mean_edge(const std::vector<Vec2>& polygon);
// The upper median of `values` (by selection, reordering them), or `if_empty`.
double upper_median(std::vector<double>& values, double if_empty);

// Items (ids) bucketed by their bounding box in a uniform grid of the plane, so a query
// costs the items near it, not all of them: on a dense façade a patch holds 10^3-10^4
// faces and a linear scan per rim point or per CDT vertex would dominate the fusion.
class Grid2 {
 public:
  explicit Grid2(double cell);
  void insert(int32_t id, const Vec2& lo, const Vec2& hi);
  // The ids whose box may meet [lo, hi], ascending, each once.
  std::vector<int32_t> query(const Vec2& lo, const Vec2& hi) const;
  // The same ids, in no order and an id once per cell it shares with [lo, hi], to
  // `visit`: no list made and sorted (a point location asks this 10^4 times).
  template <class Visit>
  void visit(const Vec2& lo, const Vec2& hi, Visit&& visit) const {
    const int64_t x0 = at(lo[0]), y0 = at(lo[1]), x1 = at(hi[0]), y1 = at(hi[1]);
    if (static_cast<double>(x1 - x0 + 1) * static_cast<double>(y1 - y0 + 1) >
        static_cast<double>(cells_.size())) {
      for (const auto& [k, ids] : cells_) {
        for (int32_t id : ids)
          visit(id);
      }
      return;
    }
    for (int64_t x = x0; x <= x1; ++x) {
      for (int64_t y = y0; y <= y1; ++y) {
        const auto it = cells_.find(key(x, y));
        if (it == cells_.end()) continue;
        for (int32_t id : it->second)
          visit(id);
      }
    }
  }

 private:
  double cell_;
  std::unordered_map<uint64_t, std::vector<int32_t>> cells_;
  int64_t at(double v) const;
  static uint64_t key(int64_t x, int64_t y);
};

// The bounding box of points.
std::pair<Vec2, Vec2> bounds(std::initializer_list<Vec2> points);

}  // namespace semanticmesh::fusion::detail
