#pragma once
// A loaded glTF model as a triangle soup (internal to io): the default scene's nodes
// with their transforms, y-up turned into 3D Tiles' z-up, texture coordinates in OBJ's
// convention, one material per glTF material used.

#include <tiny_gltf.h>

#include <filesystem>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/glb.hpp"

namespace semanticmesh::io::detail {

// Positions: node matrices, then (x, y, z) -> (x, -z, y), then + `center` (RTC_CENTER /
// CESIUM_RTC, already z-up). `file` names the content in messages and its textures
// ("<stem>_img<k>.<ext>" beside it). Errors for accessors or indices out of range.
// With `features` and SemanticMesh's building_part table in the model: soup group g is
// table row g (named by its component_id, of its class), `features` gets each row's
// building and component, and a face is in the group of its first corner's
// _FEATURE_ID_0 (feature ids outside the table: no group).
MeshSoup gltf_to_soup(const tinygltf::Model& model, const Vec3& center,
                      const std::filesystem::path& file, Diagnostics& d,
                      std::vector<GlbGroupFeature>* features = nullptr);

}  // namespace semanticmesh::io::detail
