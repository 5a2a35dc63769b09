#pragma once
// --component-texture, shared by `fuse` and `run` (internal to app).

#include <CLI/CLI.hpp>
#include <string>

#include "semanticmesh/fusion/option_names.hpp"

namespace semanticmesh::app {

inline void add_component_texture_option(CLI::App& cmd, fusion::FuseOptions::Texture& texture) {
  cmd.add_option_function<std::string>(
         "--component-texture",
         [&texture](const std::string& name) {
           texture = fusion::parse_texture(name).value_or(fusion::FuseOptions::Texture::Photo);
         },
         "how fused components are textured: photo (the facade's own texture under each, "
         "where the mesh has one; else as library) or library (the component's material); a "
         "placement's \"texture\" property wins")
      ->check(CLI::IsMember(fusion::texture_names()))
      ->default_str("photo");
}

}  // namespace semanticmesh::app
