#pragma once
// Constrained Delaunay triangulation of a 2D polygon with holes and interior points
// (CGAL, the only CGAL code of synth). Internal to synth.

#include <array>
#include <vector>

#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::synth::detail {

// `rings[0]` is the outer boundary, the others holes; `points` are extra interior
// vertices. Returns counter-clockwise triangles as indices into the concatenation of all
// ring points (in order) followed by `points`. Every ring edge is kept as an edge.
// Empty when rings cross each other or points coincide (the caller's inputs are wrong).
std::vector<std::array<int32_t, 3>> triangulate_domain(const std::vector<Ring>& rings,
                                                       const std::vector<Point2>& points);

}  // namespace semanticmesh::synth::detail
