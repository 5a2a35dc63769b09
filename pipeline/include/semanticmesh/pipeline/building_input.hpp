#pragma once
// What `fuse` and `compare` read before any method runs: one building's mesh with its
// frame, its placements in that frame, the component library and an optional reference
// model - the same checks and the same messages for both.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/fusion/fuse_options.hpp"
#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/mesh/repair.hpp"

namespace semanticmesh::pipeline {

struct BuildingInputArgs {
  std::string mesh, placements, building, library, origin, reference;
  std::string frames = "auto";
  double max_distance = 2.0;
};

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

struct BuildingInputRead {
  std::optional<BuildingInput> input;  // set when nothing stood in the way
  Diagnostics diagnostics;             // everything said, warnings too, in order
  // The arguments themselves are wrong (--frames, --origin, no library to be found), as
  // opposed to a file that cannot be used.
  bool bad_arguments = false;
};

// Reads and checks everything in `args`.
BuildingInputRead read_building_input(const BuildingInputArgs& args);

}  // namespace semanticmesh::pipeline
