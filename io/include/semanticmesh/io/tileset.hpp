#pragma once
// The layout of a tile set on disk: which OBJ files make up which tile, and the frame
// they are in. Only names are looked at here; meshes are read later, a tile at a time.
//
// ContextCapture layout:
//   DIR/metadata.xml                      the frame (read_tileset_metadata)
//   DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>.obj          the tile's root OBJ
//   DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>_L<n>_*.obj   level-of-detail n children, which
//                                                   together cover the tile
// Entries of DIR/Data that are not Tile_* folders, and other files in the tile folders
// (.mtl, textures), are ignored. Tiles come sorted by name, files by file name (byte
// order), so the same folder gives the same layout on every machine.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"

namespace semanticmesh::io {

struct TileFiles {
  std::string name;                         // the folder name, "Tile_+001_-002"
  std::vector<std::filesystem::path> objs;  // the OBJs that make up the tile, sorted
  std::string problem;  // why the folder has nothing to read (objs empty), else empty
};

struct TileSetLayout {
  LocalFrame frame;
  std::filesystem::path dir;     // as given
  std::vector<TileFiles> tiles;  // sorted by name
};

struct TileSetReadOptions {
  // nullopt: each tile's root OBJ only. n: the tile's `_L<n>_` files instead, all of
  // them (they cover the tile together).
  std::optional<int> lod;
};

// Errors: DIR missing or not a folder, no DIR/metadata.xml, the metadata's own errors,
// no DIR/Data folder, a negative lod, no usable tile at all (with each folder's problem as
// a warning). A Tile_* folder without its root OBJ, or without files of the requested
// level of detail, is a tile with `problem` set (it lists the levels the folder has): not
// a warning here, since the buildings on it are the caller's to report as incomplete.
Result<TileSetLayout> read_tileset_layout(const std::filesystem::path& dir,
                                          const TileSetReadOptions& options = {});

// A tile set of one mesh file: one tile named after the file's stem, in `frame`.
TileSetLayout single_mesh_tileset(const std::filesystem::path& mesh, const LocalFrame& frame);

}  // namespace semanticmesh::io
