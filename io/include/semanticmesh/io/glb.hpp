#pragma once
// One building as binary glTF 2.0 (.glb), the content format of 3D Tiles 1.1: geometry
// anchored at an east-north-up frame (float32 positions stay within millimetres), the
// original textures embedded byte for byte, and the semantics twice - as the 3D Tiles
// metadata extensions (EXT_mesh_features + EXT_structural_metadata: one feature per
// semantic group, a property table with its class, id, building and library component)
// and as plain node extras for viewers that know no extensions.
// Thread safety: free function over its arguments; safe to call concurrently.

#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/texture_crop.hpp"

namespace semanticmesh::io {

// What a feature of a GLB is beyond its group: the building it belongs to and the
// library component it is an instance of ("" for a surface).
struct GlbGroupFeature {
  std::string building_id;
  std::string component;

  bool operator==(const GlbGroupFeature&) const = default;
};

struct GlbOptions {
  std::string building_id;  // required: every feature names its building
  std::string crs_text;     // the soup's CRS as text (EPSG:n, ENU:lat,lon, WKT): scene extras
  Vec3 origin{0, 0, 0};     // the soup's frame origin, in the CRS: scene extras
  // Where the ENU frame is anchored, in the soup's coordinates (e.g. the centre of its
  // bounding box). Positions are written relative to it, so they stay small.
  Vec3 enu_origin_local{0, 0, 0};
  // Row-major 3x3, soup axes -> local east-north-up axes: the identity when the soup is
  // already east-north-up (a projected CRS, up to meridian convergence). Any invertible
  // linear map works (e.g. a rotation times diag(s, s, 1) for a projection's scale
  // factor); normals go through its inverse transpose. The caller (tiling) computes it.
  std::array<double, 9> enu_rotation{1, 0, 0, 0, 1, 0, 0, 0, 1};
  // Group name -> library component name ("window_0007" -> "window"); groups not listed
  // (surfaces) get an empty `component`.
  std::map<std::string, std::string> component_of_group;
  // Per soup group, when not empty (one entry per group): the building and library
  // component of its feature, for content that merges several buildings (a level of
  // detail, whose groups may share names). Overrides building_id and component_of_group
  // for the features; building_id still names the mesh, node and scene.
  std::vector<GlbGroupFeature> group_features;
  // Meshopt: positions quantized to 16 bits on a grid over the mesh's box (its node's
  // scale and translation undo it; KHR_mesh_quantization), normals to 8 bits, indices in
  // vertex-cache order, and the vertex and index data compressed with meshoptimizer's
  // encoder (EXT_meshopt_compression, no fallback data: both extensions required).
  enum class Compression { None, Meshopt };
  Compression compression = Compression::None;
  // WebP: each texture decoded and encoded again as lossy WebP at texture_quality
  // (EXT_texture_webp, no fallback image: required). Original: embedded as they are.
  enum class TextureFormat { Original, Webp };
  TextureFormat texture_format = TextureFormat::Original;
  int texture_quality = 85;
  // Each texture cut to the parts the mesh's faces use (crop_textures, texture_crop.hpp)
  // before it is embedded: a building uses a small share of its tile's atlas. Off: the
  // images embedded whole, as they are.
  bool crop_textures = false;
  TextureCropOptions crop;
};

// Writes `path` through "<path>.part", renamed when complete: all or nothing.
//
// Layout: the scene's one node (named building_id) holds one mesh with one primitive per
// material (faces without a material first), each a single draw call in a client. The
// semantic groups present are its features (named like the OBJ group, e.g. window_0007,
// in group order; faces without a group form a last one, "unclassified"): rows of the
// property table, and for plain glTF readers the mesh's extras `features` (the same
// {class, component_id, building_id, component} at each feature id).
// Positions are float32 enu_rotation * (p - enu_origin_local) in glTF's y-up axes
// (x east, y up, z south), as 3D Tiles expects of glTF content: a tile whose transform
// is the ENU -> ECEF frame at the anchor places them. Vertices are split per unique
// (position, texture coordinate, normal, group) corner within a primitive; normals come from
// the soup where its corners have them, else are area-weighted face normals averaged per
// (group, position) - sharp between groups, smooth within one. v is flipped (glTF's
// texture origin is the top left). Feature id = the group's index among the groups
// present, in `_FEATURE_ID_0` (FLOAT) of every vertex.
//
// Errors (nothing written): an empty mesh, inconsistent soup arrays, non-finite
// positions or texture coordinates, an empty building_id, a singular enu_rotation,
// strings that are not UTF-8, output over the 4 GiB GLB limit, write failures.
// Warnings (written anyway): a texture that cannot be read or is neither JPEG nor PNG
// (its material goes without it), corners without texture coordinates in a primitive
// that has them (given (0, 0)), positions over 16 km from the anchor (float32 then loses
// the millimetre).
Diagnostics write_glb(const MeshSoup& soup, const std::filesystem::path& path,
                      const GlbOptions& options);

// A GLB read back with its features - one this writer wrote, to make a coarser level
// of detail from: soup group g is feature g (named by its component_id, of its
// semantic class) and group_features[g] its building and component. Positions are in
// the GLB's own frame, y-up turned back to z-up (as parse_tiles3d_content gives them),
// texture images embedded (texture_bytes), bit-identical positions welded. A GLB
// without SemanticMesh's property table reads without groups. Errors: those of
// parse_tiles3d_content, and a corrupt property table.
struct GlbAnchor {  // GlbOptions' placement, from the scene's extras
  Vec3 origin{0, 0, 0};
  Vec3 enu_origin_local{0, 0, 0};
  std::array<double, 9> enu_rotation{};
};
struct GlbContent {
  MeshSoup soup;
  std::vector<GlbGroupFeature> group_features;
  // Where the writer anchored it: a point p of the soup it was written from is
  // enu_origin_local + enu_rotation^-1 * (its position here). Nothing when the scene has
  // no such extras (other software's GLB).
  std::optional<GlbAnchor> anchor;
};
Result<GlbContent> read_glb(const std::filesystem::path& path);

}  // namespace semanticmesh::io
