#include "semanticmesh/pipeline/glb_output.hpp"

#include "glb_content.hpp"
#include "semanticmesh/io/glb.hpp"
#include "semanticmesh/tiling/enu_anchor.hpp"

namespace semanticmesh::pipeline {

Result<nlohmann::ordered_json> write_glb_content(
    const tiling::FrameToGlobe& globe, const LocalFrame& tileset_frame, const MeshSoup& soup,
    const Vec3& centre, const std::filesystem::path& out_dir, const std::string& uri,
    const std::string& id, const std::map<std::string, std::string>& component_of_group,
    const GlbEncoding& encoding) {
  io::GlbOptions g;
  g.building_id = id;
  g.component_of_group = component_of_group;
  encode_as(encoding, g);
  return write_glb_content_with(globe, tileset_frame, soup, centre, out_dir, uri, std::move(g));
}

void encode_as(const GlbEncoding& encoding, io::GlbOptions& g) {
  g.compression =
      encoding.meshopt ? io::GlbOptions::Compression::Meshopt : io::GlbOptions::Compression::None;
  g.texture_format =
      encoding.webp ? io::GlbOptions::TextureFormat::Webp : io::GlbOptions::TextureFormat::Original;
  g.texture_quality = encoding.texture_quality;
  g.crop_textures = encoding.crop_textures;
}

Result<nlohmann::ordered_json> write_glb_content_with(const tiling::FrameToGlobe& globe,
                                                      const LocalFrame& tileset_frame,
                                                      const MeshSoup& soup, const Vec3& centre,
                                                      const std::filesystem::path& out_dir,
                                                      const std::string& uri, io::GlbOptions g) {
  const Vec3 origin = soup.frame ? soup.frame->origin : tileset_frame.origin;
  Vec3 in_tileset{};  // the anchor in the tile set's frame, which `globe` maps
  for (int k = 0; k < 3; ++k)
    in_tileset[k] = centre[k] + origin[k] - tileset_frame.origin[k];
  Result<tiling::EnuAnchor> anchor = tiling::enu_anchor(globe, in_tileset);
  if (!anchor) return {std::nullopt, std::move(anchor.diagnostics)};
  // Mesh metres are grid metres: rotation times the projection's scale (horizontal).
  g.crs_text = to_string(tileset_frame.crs);
  g.origin = origin;
  g.enu_origin_local = centre;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      g.enu_rotation[3 * i + j] = anchor->rotation[i][j] * (j < 2 ? anchor->scale : 1.0);
  }
  const Diagnostics w = io::write_glb(soup, out_dir / uri, g);
  if (w.has_errors()) return {std::nullopt, w};
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const Vec3& p : soup.positions) {
    for (int i = 0; i < 3; ++i) {
      double e = 0;
      for (int j = 0; j < 3; ++j)
        e += g.enu_rotation[3 * i + j] * (p[j] - centre[j]);
      lo[i] = std::min(lo[i], e);
      hi[i] = std::max(hi[i], e);
    }
  }
  nlohmann::ordered_json r = {{"uri", uri},
                              {"box_min", {lo[0], lo[1], lo[2]}},
                              {"box_max", {hi[0], hi[1], hi[2]}},
                              {"transform", anchor->transform}};
  return make_result(std::move(r), w);
}

Diagnostics write_glb_file(const MeshSoup& soup, const std::filesystem::path& path,
                           const std::string& id,
                           const std::map<std::string, std::string>& component_of_group) {
  const Bounds box = bounds(soup);
  const Vec3 anchor{(box.min[0] + box.max[0]) / 2, (box.min[1] + box.max[1]) / 2, box.min[2]};
  if (soup.frame) {
    Result<tiling::FrameToGlobe> globe = tiling::FrameToGlobe::create(*soup.frame);
    if (!globe) return globe.diagnostics;
    Result<nlohmann::ordered_json> r =
        write_glb_content(*globe, *soup.frame, soup, anchor, path.parent_path(),
                          path.filename().string(), id, component_of_group);
    return r.diagnostics;
  }
  io::GlbOptions g;
  g.building_id = id;
  g.enu_origin_local = anchor;
  g.component_of_group = component_of_group;
  Diagnostics d = io::write_glb(soup, path, g);
  d.warning(path.string(), 0,
            "the mesh has no frame (# SRS / # SRSOrigin): the GLB is not georeferenced, its "
            "axes are the mesh's taken as east, north, up");
  return d;
}

tiling::TileContent tile_content(const nlohmann::json& r) {
  tiling::TileContent c;
  c.uri = r["uri"].get<std::string>();
  for (int k = 0; k < 3; ++k) {
    c.box_min[k] = r["box_min"][k].get<double>();
    c.box_max[k] = r["box_max"][k].get<double>();
  }
  for (int k = 0; k < 16; ++k)
    c.transform[k] = r["transform"][k].get<double>();
  return c;
}

}  // namespace semanticmesh::pipeline
