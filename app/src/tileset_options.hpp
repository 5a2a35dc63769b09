#pragma once
// The options `run` and `split` share to name a tile set: --tiles with the options of its
// formats (internal to app).

#include <CLI/CLI.hpp>

#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::app {

// Registers --tiles (required), --srs, --origin, --lod and --geometric-error.
void add_tileset_options(CLI::App& cmd, pipeline::TilesetArgs& args);

}  // namespace semanticmesh::app
