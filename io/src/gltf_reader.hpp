#pragma once
// A loaded glTF model as a triangle soup (internal to io): the default scene's nodes
// with their transforms, y-up turned into 3D Tiles' z-up, texture coordinates in OBJ's
// convention, one material per glTF material used.

#include <tiny_gltf.h>

#include <filesystem>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io::detail {

// Positions: node matrices, then (x, y, z) -> (x, -z, y), then + `center` (RTC_CENTER /
// CESIUM_RTC, already z-up). `file` names the content in messages and its textures
// ("<stem>_img<k>.<ext>" beside it). Errors for accessors or indices out of range.
MeshSoup gltf_to_soup(const tinygltf::Model& model, const Vec3& center,
                      const std::filesystem::path& file, Diagnostics& d);

}  // namespace semanticmesh::io::detail
