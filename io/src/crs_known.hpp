#pragma once
// Whether PROJ (through GDAL) knows a CRS, asked where a file names it, so the message can
// point at that file and line rather than surface later in a transformation (internal to io).

#include <string>

#include "semanticmesh/core/frame.hpp"

namespace semanticmesh::io::detail {

// Empty when PROJ knows `crs` (ENU frames need no PROJ: always known); else why not.
std::string unknown_crs_problem(const Crs& crs);

}  // namespace semanticmesh::io::detail
