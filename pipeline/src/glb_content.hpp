#pragma once
// write_glb_content (glb_output.hpp) with the GLB's options given whole (internal to
// pipeline): a level of detail names each feature's building itself.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "semanticmesh/io/glb.hpp"
#include "semanticmesh/pipeline/glb_output.hpp"
#include "semanticmesh/tiling/geodesy.hpp"

namespace semanticmesh::pipeline {

// The encoding's options set in `g`.
void encode_as(const GlbEncoding& encoding, io::GlbOptions& g);

// `g`'s building_id, component_of_group and group_features are used as given; its frame
// and anchor fields are set here.
Result<nlohmann::ordered_json> write_glb_content_with(const tiling::FrameToGlobe& globe,
                                                      const LocalFrame& tileset_frame,
                                                      const MeshSoup& soup, const Vec3& centre,
                                                      const std::filesystem::path& out_dir,
                                                      const std::string& uri, io::GlbOptions g);

}  // namespace semanticmesh::pipeline
