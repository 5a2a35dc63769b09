#pragma once
// The materials of a GLB (internal to io): pbrMetallicRoughness from the OBJ material,
// its texture embedded as the original JPEG / PNG bytes (never decoded or re-encoded, so
// the GLB shows exactly the photogrammetric texture and writing stays fast).

#include <tiny_gltf.h>

#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/glb.hpp"

namespace semanticmesh::io::detail {

struct GlbMaterials {
  std::vector<int> index;      // glTF material of each soup material, -1 when no face uses it
  std::vector<bool> textured;  // whether that glTF material has a baseColorTexture
};

// Adds a material for every soup material a face uses, each texture file once (image in a
// bufferView of its own). A texture that cannot be read or is neither JPEG nor PNG (the
// two formats glTF allows) is a warning: the material is written without it.
// With options.texture_format WebP, each image is embedded as WebP instead
// (EXT_texture_webp, required), or as it is with a warning when it cannot be decoded.
GlbMaterials append_materials(tinygltf::Model& model, const MeshSoup& soup,
                              const GlbOptions& options, Diagnostics& diags);

}  // namespace semanticmesh::io::detail
