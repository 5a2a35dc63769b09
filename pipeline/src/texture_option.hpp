#pragma once
// --component-texture, shared by `fuse` and `run` (internal to pipeline).

#include <CLI/CLI.hpp>
#include <string>

#include "semanticmesh/fusion/fuser.hpp"

namespace semanticmesh::pipeline {

inline void add_component_texture_option(CLI::App& cmd, fusion::FuseOptions::Texture& texture) {
  cmd.add_option_function<std::string>(
         "--component-texture",
         [&texture](const std::string& name) {
           texture = name == "photo" ? fusion::FuseOptions::Texture::Photo
                                     : fusion::FuseOptions::Texture::Library;
         },
         "how fused components are textured: photo (the facade's own texture under each, "
         "where the mesh has one; else as library) or library (the component's material); a "
         "placement's \"texture\" property wins")
      ->check(CLI::IsMember({"photo", "library"}))
      ->default_str("photo");
}

inline const char* texture_name(fusion::FuseOptions::Texture t) {
  return t == fusion::FuseOptions::Texture::Photo ? "photo" : "library";
}

}  // namespace semanticmesh::pipeline
