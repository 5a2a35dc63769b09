#pragma once
// Small 2D geometry on the parameter plane u (internal to fusion): orientation,
// barycentric coordinates, crossings and places along a closed polyline (the rim).

#include <array>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion::detail {

// Twice the signed area of triangle oab (positive when counter-clockwise).
double cross(const Vec2& o, const Vec2& a, const Vec2& b);
// Barycentric coordinates of p in triangle abc.
std::array<double, 3> barycentric(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c);
// Whether segments pq and ab cross properly.
bool segments_cross(const Vec2& p, const Vec2& q, const Vec2& a, const Vec2& b);
// Even-odd test of p against a simple polygon.
bool inside_polygon(const std::vector<Vec2>& poly, const Vec2& p);
// Position of p along the closed polyline `rim` as k + t when it lies on edge k (within
// 1e-9 relative), or -1.
double rim_parameter(const std::vector<Vec2>& rim, const Vec2& p);
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b);
// Mean edge length of a closed polygon.
double mean_edge(const std::vector<Vec2>& polygon);

}  // namespace semanticmesh::fusion::detail
