#pragma once
// What `fuse` and `compare` read before any method runs (internal to pipeline): one
// building's mesh with its frame, its placements in that frame, the component library
// and an optional reference model - the same options, the same checks, the same messages.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/mesh.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/core/repair.hpp"
#include "semanticmesh/fusion/fuser.hpp"

namespace semanticmesh::pipeline {

struct BuildingInputArgs {
  std::string mesh, placements, building, library, origin, reference;
  std::string frames = "auto";
  double max_distance = 2.0;
};

// Registers --mesh, --placements, --building, --library, --origin, --max-distance and
// --frames (the options both commands share; each adds --reference with its own meaning).
void add_building_input_options(CLI::App& cmd, BuildingInputArgs& args);

struct BuildingInput {
  MeshSoup soup;  // the mesh as read, repaired when it was not a polygon mesh
  Mesh mesh;      // built from soup
  size_t input_faces = 0, input_loops = 0;  // of the file as read
  RepairReport repair;
  Vec3 origin{0, 0, 0};          // the frame origin placements are taken relative to
  PlacementSet placements;       // as read, in the CRS
  std::vector<Placement> local;  // the same, centres in the mesh's frame
  std::vector<Component> library;
  std::string library_dir;
  std::optional<MeshSoup> reference;  // when args.reference is set
  fusion::FuseOptions::Frames frames = fusion::FuseOptions::Frames::Auto;
};

// Reads and checks everything in `args`, printing diagnostics (warnings too) as it goes.
// Returns kExitOk and fills `out`, or the exit status: kExitUsageError for bad options,
// kExitInputError for a file that cannot be used.
int load_building_input(const BuildingInputArgs& args, BuildingInput& out);

}  // namespace semanticmesh::pipeline
