#pragma once
// PLY (ascii, binary little- and big-endian) and OFF readers. PLY is read by our own
// parser (header checked with line numbers, lists bounded by the file's size), OFF by
// CGAL's; both add index and finiteness checks and triangulate polygons like OBJ's.
// Positions and faces only: PLY vertex colours and texture coordinates are not read (a
// warning says so).

#include <filesystem>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

Result<MeshSoup> read_ply(const std::filesystem::path& path);
// The same for a PLY file's bytes already in memory; `display_name` names it in diagnostics.
Result<MeshSoup> parse_ply(std::string_view bytes, const std::string& display_name);
Result<MeshSoup> read_off(const std::filesystem::path& path);

}  // namespace semanticmesh::io
