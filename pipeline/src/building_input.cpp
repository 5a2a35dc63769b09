#include "building_input.hpp"

#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/option_names.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/pipeline/cli.hpp"

namespace semanticmesh::pipeline {

namespace fs = std::filesystem;

void add_building_input_options(CLI::App& cmd, BuildingInputArgs& a) {
  cmd.add_option("--mesh", a.mesh,
                 "the building's mesh (.obj, .ply, .off); its frame comes from the file")
      ->required();
  cmd.add_option("--placements", a.placements, "placements (GeoJSON, in the frame's CRS)")
      ->required();
  cmd.add_option("--building", a.building,
                 "use the placements of this building id (default: those on the mesh)");
  cmd.add_option("--library", a.library,
                 "component library folder (default: ../components beside the mesh's folder)");
  cmd.add_option("--frames", a.frames,
                 "deformation frames: auto (from rim roughness), surface or component")
      ->check(CLI::IsMember(fusion::frames_names()))
      ->capture_default_str();
  cmd.add_option("--origin", a.origin, "override the frame origin X,Y,Z of the mesh");
  cmd.add_option("--max-distance", a.max_distance,
                 "without --building: placements within this many metres of the mesh are used")
      ->capture_default_str();
}

int load_building_input(const BuildingInputArgs& a, BuildingInput& in) {
  const std::optional<fusion::FuseOptions::Frames> frames = fusion::parse_frames(a.frames);
  if (!frames) {  // --frames checks its value; this is for callers that fill args themselves
    std::cerr << "error: --frames must be auto, surface or component\n";
    return kExitUsageError;
  }
  in.frames = *frames;
  Result<MeshSoup> read = io::read_mesh(a.mesh);
  print_diagnostics(read.diagnostics);
  if (!read) return kExitInputError;
  in.soup = std::move(*read);
  MeshSoup& soup = in.soup;
  if (!a.origin.empty()) {
    Result<Vec3> o = parse_origin(a.origin);
    if (!o) {
      print_diagnostics(o.diagnostics);
      return kExitUsageError;
    }
    in.origin = *o;
    if (soup.frame) soup.frame->origin = in.origin;
  } else if (soup.frame) {
    in.origin = soup.frame->origin;
  } else {
    std::cerr << a.mesh
              << ": warning: no frame in the file (# SRS / # SRSOrigin) and no --origin: "
                 "placements are taken in the mesh's own coordinates\n";
  }
  in.input_faces = soup.face_count();
  in.input_loops = analyze_topology(soup).border_loops;
  if (!is_polygon_mesh(soup)) in.repair = repair_soup(soup);
  Result<Mesh> built = build_mesh(soup);
  print_diagnostics(built.diagnostics);
  if (!built) return kExitInputError;
  in.mesh = std::move(*built);

  Result<PlacementSet> placements = io::read_placements(a.placements);
  print_diagnostics(placements.diagnostics);
  if (!placements) return kExitInputError;
  in.placements = std::move(*placements);
  in.library_dir = a.library;
  if (in.library_dir.empty()) {
    const fs::path guess = fs::path(a.mesh).parent_path().parent_path() / "components";
    if (!fs::exists(guess / "manifest.json")) {
      std::cerr << "error: no --library given and no components/ beside the mesh's folder\n";
      return kExitUsageError;
    }
    in.library_dir = guess.string();
  }
  Result<std::vector<Component>> library = io::read_component_library(in.library_dir);
  print_diagnostics(library.diagnostics);
  if (!library) return kExitInputError;
  in.library = std::move(*library);
  if (!a.reference.empty()) {
    Result<MeshSoup> ref = io::read_mesh(a.reference);
    print_diagnostics(ref.diagnostics);
    if (!ref) return kExitInputError;
    in.reference = std::move(*ref);
  }
  in.local = in.placements.placements;
  for (Placement& p : in.local) {
    for (int k = 0; k < 3; ++k)
      p.centre[k] -= in.origin[k];
  }
  return kExitOk;
}

}  // namespace semanticmesh::pipeline
