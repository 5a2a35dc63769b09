#pragma once
// A mesh as a GLB content of the district's 3D Tiles (for run, fuse and convert):
// anchored in an east-north-up frame at its centre, written with io::write_glb, described
// for the tile tree by the record it returns (uri, ENU box, ENU -> ECEF transform).

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/tile_tree.hpp"

namespace semanticmesh::pipeline {

// How the GLBs of a run are encoded (io::GlbOptions' compression and texture format):
// `run --compress`, `--texture-format` and `--texture-crop`.
struct GlbEncoding {
  bool meshopt = false;  // EXT_meshopt_compression + KHR_mesh_quantization
  bool webp = false;     // EXT_texture_webp
  int texture_quality = 85;
  // Textures cut to what each GLB's faces use (io::crop_textures): `--texture-crop`.
  bool crop_textures = true;
};

// `globe` is the tile set's frame's (not shared between threads); `soup` has its own frame
// in the same CRS; `anchor` is where its ENU frame sits, in the soup's coordinates (a
// building's: its frame origin, the footprint's centroid; a remainder's: its box centre).
// Returns {"uri", "box_min", "box_max", "transform"}, or an error.
Result<nlohmann::ordered_json> write_glb_content(
    const tiling::FrameToGlobe& globe, const LocalFrame& tileset_frame, const MeshSoup& soup,
    const Vec3& anchor, const std::filesystem::path& out_dir, const std::string& uri,
    const std::string& id, const std::map<std::string, std::string>& component_of_group,
    const GlbEncoding& encoding = {});

// One mesh file as GLB (`convert`, `fuse` with a .glb output): in an ENU frame at its box
// centre (ground level) when the soup has a frame, else as it is, with a warning.
Diagnostics write_glb_file(const MeshSoup& soup, const std::filesystem::path& path,
                           const std::string& id,
                           const std::map<std::string, std::string>& component_of_group = {});

// The record above as the tile tree's content.
tiling::TileContent tile_content(const nlohmann::json& record);

}  // namespace semanticmesh::pipeline
