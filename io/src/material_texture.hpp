#pragma once
// A material's texture image as the GLB writer and the texture cutters see it (internal
// to io): where it is, its bytes, and a new image put in its place.

#include <filesystem>
#include <memory>
#include <string>

#include "file_bytes.hpp"
#include "semanticmesh/core/material.hpp"

namespace semanticmesh::io::detail {

// Its resolved path, else the name the .mtl gave it.
inline std::filesystem::path texture_file(const Material& m) {
  return m.texture_path.empty() ? std::filesystem::path(m.texture) : m.texture_path;
}

// The image: the bytes the material embeds, else its file's.
inline Result<std::shared_ptr<const std::string>> texture_image(const Material& m) {
  if (m.texture_bytes) return make_result(std::shared_ptr<const std::string>(m.texture_bytes), {});
  Result<std::string> read = read_file_bytes(texture_file(m));
  if (!read) return {std::nullopt, std::move(read.diagnostics)};
  return make_result(std::make_shared<const std::string>(std::move(*read)),
                     std::move(read.diagnostics));
}

// `bytes` (a new JPEG) as the material's texture, named `name` beside where the old one was.
inline void replace_texture(Material& m, std::shared_ptr<const std::string> bytes,
                            const std::string& name) {
  m.texture_bytes = std::move(bytes);
  m.texture = name;
  m.texture_path =
      m.texture_path.empty() ? std::filesystem::path(name) : m.texture_path.parent_path() / name;
}

}  // namespace semanticmesh::io::detail
