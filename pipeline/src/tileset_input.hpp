#pragma once
// The tile set as `split` and `run` take it (internal to pipeline): a ContextCapture
// folder of OBJ or OSGB tiles, a 3D Tiles set (tiles3d_input.hpp), or one mesh file with
// --srs/--origin, told apart by what --tiles names; each tile's files read together; each
// tile's extent before any tile is read: OBJ from a scan of its vertices, OSGB from its
// root file's bounding sphere, 3D Tiles from its bounding volume.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/tiles3d.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/pipeline/district_job.hpp"
#include "semanticmesh/pipeline/tileset_description.hpp"
#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::pipeline {

struct TilesetInput {
  io::TileSetLayout layout;
  std::vector<io::Tiles3dContent> contents;  // 3D Tiles: per tile, its content
  // Per tile: its extent; for a tile that cannot be scanned, the cell its name gives in
  // the tile grid (tiling::estimate_unknown_extents), so its buildings are known.
  std::vector<tiling::TileExtent> extents;
  // Per tile: why nothing of it can be read (its folder has no OBJ, an OBJ cannot be
  // opened or scanned), as "file: error: ..."; empty for a tile that can be read.
  std::vector<std::string> unreadable;
  Diagnostics tile_errors;              // the same, as diagnostics, for printing
  std::optional<MeshSoup> single_mesh;  // a one-file tile set, already read
};

// Errors: the layout's, a single mesh without --srs or unreadable, --srs/--origin or
// --geometric-error given for a ContextCapture folder, --lod for 3D Tiles. A tile that
// cannot be read is not an error of the whole: it is marked in `unreadable` (a district
// job goes on without it).
Result<TilesetInput> open_tileset_input(const TilesetArgs& args);

// Tile k's faces in the layout's frame: its OBJ files (the root, or a level of detail's
// children) together, its OSGB tree's chosen level, or its 3D Tiles content.
Result<MeshSoup> read_tile(const TilesetInput& input, size_t k);

// An id as a file name: characters other than letters, digits and - _ . + become '_'
// (footprint ids come from GIS attributes and may hold anything).
std::string file_stem(const std::string& id);

}  // namespace semanticmesh::pipeline
