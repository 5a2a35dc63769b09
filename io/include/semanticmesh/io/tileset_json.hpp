#pragma once
// 3D Tiles 1.1 tileset.json from a tile hierarchy (core/tileset_node.hpp; tiling's
// build_tile_tree makes one):
//
//   {"asset": {"version": "1.1", "generator": "SemanticMesh"},
//    "geometricError": 1234.5,
//    "root": {"boundingVolume": {"region": [w, s, e, n, min_h, max_h]},
//             "geometricError": 4.9, "refine": "REPLACE", "transform": [16 numbers],
//             "content": {"uri": "lod/r.glb"},
//             "children": [{"boundingVolume": {"box": [12 numbers]}, "geometricError": 0,
//                           "refine": "ADD", "transform": [16 numbers],
//                           "content": {"uri": "buildings/b001.glb"}}, ...]}}
//
// Numbers are written shortest round-trip: reading them back gives the same doubles.
// Thread safety: a free function; safe to call concurrently on different paths.

#include <filesystem>
#include <optional>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/tileset_node.hpp"

namespace semanticmesh::io {

struct TilesetJsonOptions {
  std::string generator = "SemanticMesh";  // asset.generator
  // The tileset's geometricError (the error when none of it is drawn); the root's when unset.
  std::optional<double> geometric_error;
  int indent = 1;  // spaces per level; -1: one line
};

// All or nothing (io::write_text_file). Refused, with the tile's path ("root.children[2]")
// and nothing written: a non-finite number, a negative geometric error, a region outside
// [-pi, pi] x [-pi/2, pi/2] or with south > north or minimum height > maximum.
Diagnostics write_tileset_json(const std::filesystem::path& path, const TilesetNode& root,
                               const TilesetJsonOptions& options = {});

}  // namespace semanticmesh::io
