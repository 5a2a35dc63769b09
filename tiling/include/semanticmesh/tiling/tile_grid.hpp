#pragma once
// Where a tile that could not be scanned lies, for knowing which buildings it cost.
// ContextCapture names tiles by their cell in a regular grid (Tile_+XXX_+YYY, the
// numbers the cell's column and row), so the cell of such a tile follows from its name
// and the extents of the tiles that could be scanned.
// Thread safety: free functions over their arguments.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::tiling {

// The grid cell a tile name gives ("Tile_+001_-002" -> {1, -2}; further numbers, as in
// 3-D tilings, are ignored); nullopt for a name that gives none.
std::optional<std::array<int, 2>> tile_cell(std::string_view name);

// `extents` with every tile whose `known` is 0 given an estimate: the cell its name gives,
// placed by a least-squares fit of the known tiles' centres to their cells and as large
// as the largest known tile (a column or row of one known tile takes that tile's size as
// the pitch). A name with no cell, or no known tile at all, gets the box of every known
// tile (or an unbounded one): any building may then have had faces on it, and is
// reported so. Known extents are returned unchanged.
std::vector<TileExtent> estimate_unknown_extents(std::vector<TileExtent> extents,
                                                 const std::vector<char>& known);

}  // namespace semanticmesh::tiling
