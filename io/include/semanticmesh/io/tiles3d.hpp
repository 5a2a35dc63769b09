#pragma once
// 3D Tiles tile sets as input: tileset.json (1.0 and 1.1, external tile sets followed)
// and its mesh content, b3dm (1.0) or glb (1.1), read into ECEF soups. io knows files
// only: positions come out in ECEF (EPSG:4978) doubles, and the caller converts them
// into its CRS (tiling::CrsTransform). Bounding volumes are returned as the file gives
// them with the tile's transform, for the same reason.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

// 4x4, column-major as 3D Tiles writes it.
using Tiles3dMatrix = std::array<double, 16>;
inline constexpr Tiles3dMatrix kTiles3dIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

struct Tiles3dVolume {
  enum class Kind { Box, Region, Sphere };
  Kind kind = Kind::Box;
  // As tileset.json gives them: box 12 numbers (centre, then the x, y, z half axes),
  // region 6 (west, south, east, north in radians, minimum and maximum WGS84 height),
  // sphere 4 (centre, radius); the rest 0.
  std::array<double, 12> values{};
  // The tile's transform (root to tile product): box and sphere numbers are in its frame;
  // a region is already geodetic and ignores it.
  Tiles3dMatrix transform = kTiles3dIdentity;
};

struct Tiles3dContent {
  std::string uri;             // as written (1.0 `url` too)
  std::filesystem::path path;  // resolved against the tileset.json that names it
  std::string tile_path;       // "root.children[2]" ("... > sub.json root" across files)
  Tiles3dMatrix transform = kTiles3dIdentity;  // the tile's, content frame -> ECEF
  Tiles3dVolume volume;                        // the content's boundingVolume, else the tile's
  double geometric_error = 0;                  // the tile's
  int depth = 0;                               // root 0, across external tile sets
};

struct Tiles3dTree {
  std::string version;  // asset.version of the top tileset.json
  std::filesystem::path tileset_json;
  std::vector<Tiles3dContent> contents;  // the chosen ones, in tree order
  Tiles3dVolume root_volume;
  int max_depth = 0;  // over all tiles
  size_t tiles = 0;   // all tiles, external tile sets included
  // Every geometricError of a tile with mesh content, distinct, largest first: the
  // choices Tiles3dReadOptions::geometric_error has.
  std::vector<double> geometric_errors;
};

struct Tiles3dReadOptions {
  // nullopt: the finest tiles - the leaves' contents, and with ADD refinement every
  // content on the way down too. A value g: the cut where a viewer content with error g
  // stops refining - tiles whose geometricError <= g (or leaves), and for ADD the
  // contents of their ancestors. Refinement is inherited from the parent when absent;
  // the root's default is REPLACE.
  std::optional<double> geometric_error;
};

// `tileset_json_or_folder`: a tileset.json, or a folder holding one. A content whose uri
// is another .json is followed as an external tile set (with its tile's transform);
// cycles are refused. Errors (no tree): a missing or unparsable file (JSON syntax errors
// with their line; an external tile set's too), a tile without geometricError or
// boundingVolume, a malformed transform, implicit tiling (not supported), a remote (http)
// uri. A chosen content whose file does not exist is listed all the same: reading it
// fails, and costs its own tile only. Warnings: contents that are not meshes (pnts, i3dm,
// cmpt), skipped.
Result<Tiles3dTree> read_tiles3d_tree(const std::filesystem::path& tileset_json_or_folder,
                                      const Tiles3dReadOptions& options = {});

// The content's mesh in ECEF: glTF nodes' transforms, y-up -> z-up ((x, y, z) ->
// (x, -z, y), as 3D Tiles says), + RTC_CENTER (b3dm) or CESIUM_RTC, then
// content.transform. Texture coordinates in OBJ's convention (v = 1 - glTF's v),
// KHR_texture_transform applied. One material per glTF material used, its base colour
// as diffuse and its base colour texture as embedded bytes (texture_bytes): JPEG and PNG
// as they are, WebP re-encoded as PNG; texture names "<content stem>_img<k>.<ext>" beside
// the content. Normals are not read. Errors name the file: truncated or inconsistent
// b3dm, glTF 1.0, a required extension we do not know, accessors outside their buffers.
// Warnings: points and lines skipped, KTX2 / unreadable textures dropped (geometry kept).
Result<MeshSoup> read_tiles3d_content(const Tiles3dContent& content);

// The same for a file's bytes already in memory (the fuzz target's entry), without a
// tile transform: positions in the content's own z-up frame, RTC included. `file` names
// it in messages and places its textures.
Result<MeshSoup> parse_tiles3d_content(std::string_view bytes, const std::filesystem::path& file);

// transform * (x, y, z, 1).
Vec3 apply_transform(const Tiles3dMatrix& transform, const Vec3& p);
// a * b: b applied first (tile transforms down the tree, glTF node matrices).
Tiles3dMatrix multiply_transforms(const Tiles3dMatrix& a, const Tiles3dMatrix& b);

}  // namespace semanticmesh::io
