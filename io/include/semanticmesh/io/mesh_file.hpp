#pragma once
// Mesh files by extension: .obj, .ply, .off, .osgb in (an .osgb as the root of a tile:
// its PagedLOD tree followed to the finest level, io/osgb.hpp); .obj out.

#include <filesystem>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/obj.hpp"

namespace semanticmesh::io {

enum class MeshFormat { Obj, Ply, Off, Osgb, Unknown };
MeshFormat format_of(const std::filesystem::path& path);  // by extension, any case
std::string_view format_name(MeshFormat format);

Result<MeshSoup> read_mesh(const std::filesystem::path& path, const ObjReadOptions& options = {});
Diagnostics write_mesh(const MeshSoup& soup, const std::filesystem::path& path,
                       const ObjWriteOptions& options = {});

}  // namespace semanticmesh::io
