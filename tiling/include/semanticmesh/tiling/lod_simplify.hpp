#pragma once
// A coarser level of detail of a mesh: its parts welded where they meet, then simplified
// by meshoptimizer's edge collapses within an error bound. The texture seams, the
// borders between materials and between semantic groups stay where they are (collapses
// run along them, never across), and so, optionally, do the open borders: where a tile's
// content meets its neighbours', so the levels drawn side by side do not crack.
// Thread safety: a free function over its arguments.

#include <cstddef>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::tiling {

struct SimplifyOptions {
  // Metres: no collapse is made that would move the surface further, by meshoptimizer's
  // own (quadric) estimate; measure the result to know the true distance.
  double max_error = 0.1;
  // Positions closer than this become one first: contents written apart (a building, the
  // terrain around it) meet again, so their common border is no border.
  double weld_distance = 1e-3;
  // Keep the open borders (edges with one face) exactly.
  bool lock_border = true;
};

struct SimplifiedSoup {
  MeshSoup soup;
  size_t welded_positions = 0;  // positions that went into a nearer earlier one
  double estimated_error = 0;   // meshoptimizer's estimate, metres
};

// Faces keep their material and group, corners their texture coordinates; normals are
// dropped (the writers make them from the faces). Positions stay in the soup's units and
// frame, double precision; faces that welding makes degenerate go.
SimplifiedSoup simplify_soup(const MeshSoup& soup, const SimplifyOptions& options = {});

}  // namespace semanticmesh::tiling
