#pragma once
// The layout of a tile set on disk: which files make up which tile, and the frame they are
// in. Only names are looked at here; meshes are read later, a tile at a time.
//
// ContextCapture layout, OBJ or OSGB tiles:
//   DIR/metadata.xml                      the frame (read_tileset_metadata)
//   DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>.obj          the tile's root OBJ
//   DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>_L<n>_*.obj   level-of-detail n children, which
//                                                   together cover the tile
//   DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>.osgb         or the root of the tile's PagedLOD
//   DIR/Data/Tile_<x>_<y>/Tile_<x>_<y>_L<n>_*.osgb  tree and its levels
// A set is OBJ when any tile folder holds the tile's OBJ files, else OSGB. Entries of
// DIR/Data that are not Tile_* folders, and other files in the tile folders (.mtl,
// textures), are ignored. Tiles come sorted by name, files by file name (byte order), so
// the same folder gives the same layout on every machine. (3D Tiles sets are laid out by
// their tileset.json: io/tiles3d.hpp.)
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"

namespace semanticmesh::io {

enum class TileFormat { Obj, Osgb, Tiles3d, Mesh /* one mesh file */ };
std::string_view format_name(TileFormat format);  // "OBJ", "OSGB", "3D Tiles", "mesh file"

struct TileFiles {
  std::string name;  // the folder name, "Tile_+001_-002"; a 3D Tiles content's uri
  // OBJ: the files that make up the tile, sorted; OSGB: the root of its tree.
  std::vector<std::filesystem::path> files;
  std::string problem;      // why the folder has nothing to read (files empty), else empty
  std::vector<int> levels;  // the n of the folder's `_L<n>_` files in its format, ascending
};

struct TileSetReadOptions {
  // OBJ: nullopt: each tile's root OBJ only; n: the tile's `_L<n>_` files instead, all of
  // them (they cover the tile together). OSGB: nullopt: each branch's finest level; n:
  // the geometry of the `_L<n>_` files.
  std::optional<int> lod;
};

struct TileSetLayout {
  LocalFrame frame;
  std::filesystem::path dir;  // as given
  TileFormat format = TileFormat::Obj;
  std::optional<int> lod;        // as asked (TileSetReadOptions::lod)
  std::vector<TileFiles> tiles;  // sorted by name
};

// Errors: DIR missing or not a folder, no DIR/metadata.xml, the metadata's own errors,
// no DIR/Data folder, a negative lod, no usable tile at all (with each folder's problem as
// a warning). A Tile_* folder without its root file, or without files of the requested
// level of detail, is a tile with `problem` set (it lists the levels the folder has): not
// a warning here, since the buildings on it are the caller's to report as incomplete.
Result<TileSetLayout> read_tileset_layout(const std::filesystem::path& dir,
                                          const TileSetReadOptions& options = {});

// A tile set of one mesh file: one tile named after the file's stem, in `frame`.
TileSetLayout single_mesh_tileset(const std::filesystem::path& mesh, const LocalFrame& frame);

}  // namespace semanticmesh::io
