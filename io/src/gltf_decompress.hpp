#pragma once
// Binary glTF before tinygltf sees it (internal to io): the container checked, the
// required extensions checked against the ones we read, and compressed geometry
// (EXT_meshopt_compression, KHR_draco_mesh_compression) decoded into a plain GLB.

#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io::detail {

// `glb`: the bytes of a GLB (a .glb file, or the one inside a b3dm). Returns a GLB 2.0
// tinygltf can load without extensions of its own: the same bytes when nothing is
// compressed, else a new GLB whose BIN chunk holds the decoded views too. Errors name
// `file`: a container whose lengths disagree with its size, glTF 1.0, a required extension
// we do not read, compressed data that does not decode or points outside its buffer.
Result<std::string> decompress_glb(std::string_view glb, const std::string& file);

}  // namespace semanticmesh::io::detail
