#pragma once
// EXT_meshopt_compression for a written GLB (internal to io): the vertex and index views
// the geometry marked (glb_geometry.hpp's MeshoptView) encoded with meshoptimizer's codecs
// into the BIN chunk, their uncompressed place a fallback buffer that holds no bytes.

#include <string>
#include <vector>

#include "glb_geometry.hpp"
#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::io::detail {

// `glb` with those views compressed (mode ATTRIBUTES or TRIANGLES, no filter): every other
// view keeps its bytes, 8-byte aligned as before; buffer 1 is the fallback (byteLength
// the views' uncompressed size, EXT_meshopt_compression {fallback: true}); the
// extension is used and required. Errors: a GLB that is not one this writer made.
Result<std::string> meshopt_pack(const std::string& glb, const std::vector<MeshoptView>& views,
                                 const std::string& file);

}  // namespace semanticmesh::io::detail
