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
// `coherent`: `points` come in a spatially coherent order (each near the one before), so
// each is looked up from the last one inserted: linear instead of n^1.5 on a dense wall.
// The faces may then come in another order, so callers whose bytes are pinned keep false.
std::vector<std::array<int32_t, 3>> triangulate_domain(const std::vector<Ring>& rings,
                                                       const std::vector<Point2>& points,
                                                       bool coherent = false);

}  // namespace semanticmesh::synth::detail
