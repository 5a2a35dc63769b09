#pragma once
// The options `fuse` and `compare` share to name one building's inputs, and their reading
// with the messages printed (internal to app).

#include <CLI/CLI.hpp>
#include <optional>

#include "semanticmesh/pipeline/building_input.hpp"

namespace semanticmesh::app {

// Registers --mesh, --placements, --building, --library, --origin, --max-distance and
// --frames (each command adds --reference with its own meaning).
void add_building_input_options(CLI::App& cmd, pipeline::BuildingInputArgs& args);

// Reads the inputs, printing what was said (warnings too). Empty, with `exit_code` set
// (kExitUsageError for bad arguments, kExitInputError for a file that cannot be used), when
// they cannot be used.
std::optional<pipeline::BuildingInput> load_building_input(const pipeline::BuildingInputArgs& args,
                                                           int& exit_code);

}  // namespace semanticmesh::app
