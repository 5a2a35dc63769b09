#pragma once
// Constrained Delaunay triangulation of a 2D polygon with holes and interior points
// (CGAL, the only CGAL code of synth). Internal to synth.

#include <array>
#include <vector>

#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::synth::detail {

// A wall's outline in (s, z), counter-clockwise: the bottom row's breaks at base_z, the
// side's z breaks at s = length, the top row's breaks at eave_z, the side's at s = 0 (each
// row from 0 to length, z_breaks from base_z to eave_z, every corner once).
Ring wall_outline(const std::vector<double>& bottom, const std::vector<double>& top,
                  const std::vector<double>& z_breaks, double length, double base_z, double eave_z);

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
