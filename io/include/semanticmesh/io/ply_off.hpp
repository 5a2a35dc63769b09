#pragma once
// PLY (ascii, binary little- and big-endian) and OFF readers. CGAL's readers do the
// parsing; we add what they lack: header checks with line numbers, index and
// finiteness checks, and polygons triangulated like OBJ's. Positions and faces only:
// PLY vertex colours and texture coordinates are not read (a warning says so).

#include <filesystem>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

Result<MeshSoup> read_ply(const std::filesystem::path& path);
Result<MeshSoup> read_off(const std::filesystem::path& path);

}  // namespace semanticmesh::io
