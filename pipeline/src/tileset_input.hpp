#pragma once
// The tile set as `split` and `run` take it (internal to pipeline): a ContextCapture
// folder or one mesh file with --srs/--origin; each tile's files read together; each
// tile's extent from a scan of its vertices.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/pipeline/district_job.hpp"
#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::pipeline {

struct TilesetInput {
  io::TileSetLayout layout;
  std::vector<tiling::TileExtent> extents;  // per tile
  std::vector<char> unreadable;             // per tile: its vertices could not be scanned
  std::optional<MeshSoup> single_mesh;      // a one-file tile set, already read
};

// Errors: the layout's, a single mesh without --srs or unreadable, --srs/--origin given
// for a folder. Tiles that cannot be scanned are marked, with their diagnostics.
Result<TilesetInput> open_tileset_input(const TilesetArgs& args);

// A tile's faces: its OBJ files (the root, or a level of detail's children) together.
Result<MeshSoup> read_tile(const io::TileFiles& tile);

// An id as a file name: characters other than letters, digits and - _ . + become '_'
// (footprint ids come from GIS attributes and may hold anything).
std::string file_stem(const std::string& id);

}  // namespace semanticmesh::pipeline
