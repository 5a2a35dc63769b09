#pragma once
// MTL material libraries: newmtl, Kd, map_Kd (with its options) are interpreted; every
// other statement is kept verbatim so a round trip loses nothing.

#include <filesystem>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/material.hpp"

namespace semanticmesh::io {

// Appends the materials of `path` to `materials`; problems (missing file, bad Kd,
// missing texture) go to `diagnostics` as warnings with file and line: a material
// problem never makes the geometry unreadable.
void read_mtl(const std::filesystem::path& path, std::vector<Material>& materials,
              Diagnostics& diagnostics);

// Text of an MTL file for `materials`; texture paths relative to `out_dir`.
std::string format_mtl(const std::vector<Material>& materials,
                       const std::filesystem::path& out_dir);

}  // namespace semanticmesh::io
