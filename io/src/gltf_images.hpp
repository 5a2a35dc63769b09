#pragma once
// The image of a glTF texture as bytes a Material can embed (internal to io): JPEG and
// PNG as they are, WebP decoded and re-encoded as PNG (the rest of the program reads
// only JPEG and PNG), KTX2 refused.

#include <tiny_gltf.h>

#include <filesystem>
#include <memory>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io::detail {

struct GltfImage {
  std::shared_ptr<const std::string> bytes;  // null when the image could not be had
  std::string extension;                     // "jpg" or "png"
};

// Image `index` of `model` (a bufferView, or a file beside `file`). Problems are
// warnings naming `file` (the material goes without its texture).
GltfImage gltf_image(const tinygltf::Model& model, int index, const std::filesystem::path& file,
                     Diagnostics& d);

// The image a texture shows: EXT_texture_webp's source, else its own; -1 when none.
// KHR_texture_basisu alone (KTX2) is -1 with a warning.
int texture_image(const tinygltf::Model& model, int texture, const std::filesystem::path& file,
                  Diagnostics& d);

}  // namespace semanticmesh::io::detail
