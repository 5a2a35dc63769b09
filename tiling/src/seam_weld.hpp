#pragma once
// Welding a building's pieces along tile seams (internal to tiling).

#include <cstdint>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::tiling::detail {

struct WeldResult {
  size_t vertices_merged = 0;
  size_t faces_collapsed = 0;  // faces with two corners merged into one, dropped
};

// Merges each position into an earlier one of a different piece within `tolerance`
// (positions of one piece are never merged with each other: that is the input's own
// business). `piece[v]` names the piece position v came from. Texture coordinates stay
// per corner. Unused positions are dropped. Deterministic: the earliest position wins.
WeldResult weld_seams(MeshSoup& soup, const std::vector<int32_t>& piece, double tolerance);

}  // namespace semanticmesh::tiling::detail
