#pragma once
// What a tile set is (`semanticmesh info DIR`): its format, tiles, levels, frame, extent
// and the faces at the level a job would read - the finest unless --lod or
// --geometric-error choose another. Every tile is read to count them, one at a time.
// Thread safety: a free function; safe to call concurrently.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::pipeline {

// What --tiles names: a path ending .json, or a folder with tileset.json and no
// metadata.xml, is 3D Tiles; another file, or a missing one with a mesh file's extension,
// is one mesh; anything else is a ContextCapture folder.
enum class TilesetKind { ContextCapture, Tiles3d, Mesh };
TilesetKind tileset_kind(const std::filesystem::path& tiles);

struct TileDescription {
  std::string name;
  size_t faces = 0, vertices = 0;
  std::string problem;  // why it cannot be read ("file: error: ..."), else empty
};

struct TilesetDescription {
  io::TileFormat format = io::TileFormat::Obj;
  LocalFrame frame;  // 3D Tiles: the working frame chosen (--srs/--origin or the UTM zone)
  // OBJ and OSGB: the n of every `_L<n>_` file in the tile folders; the level read
  // (nullopt: OBJ root files, OSGB the finest).
  std::vector<int> levels;
  std::optional<int> lod;
  // 3D Tiles: asset.version, the tree's tiles and depth, the geometric errors it has
  // (largest first) and the one read at (nullopt: the finest tiles).
  std::string version;
  size_t tree_tiles = 0;
  int max_depth = 0;
  std::vector<double> geometric_errors;
  std::optional<double> geometric_error;
  Bounds extent;  // in the frame, of the tiles' extents as a job plans with them
  size_t faces = 0, vertices = 0, textures = 0;  // over the tiles read
  std::vector<TileDescription> tiles;            // sorted by name
};

// `progress(done, total)` after each tile, when set. Errors: as open_tileset_input's
// (the set cannot be used at all); a tile that cannot be read is listed with its problem.
Result<TilesetDescription> describe_tileset(
    const TilesetArgs& args, const std::function<void(size_t, size_t)>& progress = {});

}  // namespace semanticmesh::pipeline
