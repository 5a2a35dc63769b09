#pragma once
// `semanticmesh info` of a tile set (a folder or a tileset.json) rather than a mesh file
// (internal to app).

#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::app {

// Describes the set on stdout, as text or JSON; a line of progress on stderr per tile
// when it is a terminal. Returns the exit code.
int run_tileset_info(const pipeline::TilesetArgs& args, bool json);

}  // namespace semanticmesh::app
