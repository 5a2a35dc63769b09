// `semanticmesh fuse`: every placement of one building fused into its mesh, one after
// another, with a report of what happened to each.

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "component_record.hpp"
#include "glb_output.hpp"
#include "semanticmesh/core/repair.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/pipeline/cli.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;

struct FuseArgs {
  std::string mesh, placements, building, library, out, report, frames = "auto", origin, reference;
  double max_distance = 2.0;
};

int run_fuse(const FuseArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  fusion::FuseOptions options;
  if (a.frames == "auto")
    options.frames = fusion::FuseOptions::Frames::Auto;
  else if (a.frames == "surface")
    options.frames = fusion::FuseOptions::Frames::Surface;
  else if (a.frames == "component")
    options.frames = fusion::FuseOptions::Frames::Component;
  else {
    std::cerr << "error: --frames must be auto, surface or component\n";
    return kExitUsageError;
  }
  Result<MeshSoup> read = io::read_mesh(a.mesh);
  print_diagnostics(read.diagnostics);
  if (!read) return kExitInputError;
  MeshSoup soup = std::move(*read);
  Vec3 origin{0, 0, 0};
  if (!a.origin.empty()) {
    Result<Vec3> o = parse_origin(a.origin);
    if (!o) {
      print_diagnostics(o.diagnostics);
      return kExitUsageError;
    }
    origin = *o;
    if (soup.frame) soup.frame->origin = origin;
  } else if (soup.frame) {
    origin = soup.frame->origin;
  } else {
    std::cerr << a.mesh
              << ": warning: no frame in the file (# SRS / # SRSOrigin) and no --origin: "
                 "placements are taken in the mesh's own coordinates\n";
  }
  const size_t input_faces = soup.face_count();
  const size_t input_loops = analyze_topology(soup).border_loops;
  RepairReport repair;
  if (!is_polygon_mesh(soup)) repair = repair_soup(soup);
  Result<Mesh> built = build_mesh(soup);
  print_diagnostics(built.diagnostics);
  if (!built) return kExitInputError;
  Mesh mesh = std::move(*built);

  Result<PlacementSet> placements = io::read_placements(a.placements);
  print_diagnostics(placements.diagnostics);
  if (!placements) return kExitInputError;
  std::string library_dir = a.library;
  if (library_dir.empty()) {
    const fs::path guess = fs::path(a.mesh).parent_path().parent_path() / "components";
    if (!fs::exists(guess / "manifest.json")) {
      std::cerr << "error: no --library given and no components/ beside the mesh's folder\n";
      return kExitUsageError;
    }
    library_dir = guess.string();
  }
  Result<std::vector<Component>> library = io::read_component_library(library_dir);
  print_diagnostics(library.diagnostics);
  if (!library) return kExitInputError;
  std::optional<MeshSoup> reference;
  if (!a.reference.empty()) {
    Result<MeshSoup> ref = io::read_mesh(a.reference);
    print_diagnostics(ref.diagnostics);
    if (!ref) return kExitInputError;
    reference = std::move(*ref);
  }
  std::vector<Placement> local = placements->placements;
  for (Placement& p : local) {
    for (int k = 0; k < 3; ++k)
      p.centre[k] -= origin[k];
  }
  fusion::BuildingFuseOptions bo;
  bo.fuse = options;
  bo.building = a.building;
  bo.max_distance = a.max_distance;
  const fusion::BuildingFuseResult fused_building =
      fusion::fuse_building(mesh, local, *library, bo);
  const std::vector<fusion::ComponentResult>& results = fused_building.components;
  std::vector<const Placement*> used;
  for (size_t i : fused_building.placement)
    used.push_back(&placements->placements[i]);
  const size_t library_faces = fused_building.library_faces_fused;

  MeshSoup out = to_soup(mesh);
  fusion::group_surfaces_by_normal(out);
  const TopologyReport topo = analyze_topology(out);
  const fusion::QualityStats quality = fusion::triangle_quality_stats(out);
  io::ObjWriteOptions w;
  w.comment = "fused by semanticmesh fuse from " + fs::path(a.mesh).filename().string();
  std::error_code ec;
  if (fs::path(a.out).has_parent_path()) fs::create_directories(fs::path(a.out).parent_path(), ec);
  std::map<std::string, std::string> component_of_group;
  for (const auto& r : results) {
    if (r.status == fusion::ComponentResult::Status::Fused)
      component_of_group[r.group] = r.component;
  }
  const Diagnostics written =
      fs::path(a.out).extension() == ".glb"
          ? write_glb_file(out, a.out,
                           a.building.empty() ? fs::path(a.mesh).stem().string() : a.building,
                           component_of_group)
          : io::write_obj(out, a.out, w);
  print_diagnostics(written);
  if (written.has_errors()) return kExitInputError;

  size_t fused = 0, rejected = 0, failed = 0, expected_fuse = 0, fused_as_expected = 0,
         expected_reject = 0, rejected_as_expected = 0;
  nlohmann::ordered_json jr = nlohmann::ordered_json::array();
  double alpha_sum = 0;
  double beta_max = 0;
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    fused += r.status == fusion::ComponentResult::Status::Fused;
    if (r.status == fusion::ComponentResult::Status::Fused) alpha_sum += r.quality;
    rejected += r.status == fusion::ComponentResult::Status::Rejected;
    failed += r.status == fusion::ComponentResult::Status::Failed;
    if (used[i]->expect == "fuse") {
      ++expected_fuse;
      fused_as_expected += r.status == fusion::ComponentResult::Status::Fused;
    } else if (used[i]->expect == "reject") {
      ++expected_reject;
      rejected_as_expected += r.status != fusion::ComponentResult::Status::Fused;
    }
    nlohmann::ordered_json j = component_fields(r, *used[i]);
    j["patch_radius"] = r.patch_radius;
    j["seconds"] = r.seconds;
    if (reference && r.status == fusion::ComponentResult::Status::Fused) {
      // β of the component: against the same instance in the reference.
      const MeshSoup ref_part = fusion::extract_group(*reference, r.group);
      if (!ref_part.triangles.empty()) {
        const double beta =
            fusion::hausdorff_distance(fusion::extract_group(out, r.group), ref_part, {0.05});
        j["beta"] = beta;
        beta_max = std::max(beta_max, beta);
      }
    }
    jr.push_back(std::move(j));
  }
  const double gamma = fusion::face_count_ratio(out.face_count(), input_faces, library_faces);
  const double success =
      results.empty() ? 0.0 : static_cast<double>(fused) / static_cast<double>(results.size());
  nlohmann::ordered_json report;
  report["inputs"] = {{"mesh", a.mesh},
                      {"placements", a.placements},
                      {"library", library_dir},
                      {"building", a.building},
                      {"origin", {origin[0], origin[1], origin[2]}},
                      {"frames", a.frames}};
  report["input_mesh"] = {
      {"faces", input_faces}, {"border_loops", input_loops}, {"repair", repair.summary()}};
  report["output_mesh"] = {{"file", a.out},
                           {"faces", out.face_count()},
                           {"border_loops", topo.border_loops},
                           {"non_manifold_edges", topo.non_manifold_edges},
                           {"mean_triangle_quality", quality.mean}};
  report["totals"] = {
      {"placements", results.size()},
      {"fused", fused},
      {"rejected", rejected},
      {"failed", failed},
      {"success_rate", success},
      {"gamma", gamma},
      {"alpha", results.empty() ? 0.0 : alpha_sum / static_cast<double>(results.size())},
      {"beta_component_max",
       reference ? nlohmann::ordered_json(beta_max) : nlohmann::ordered_json()},
      {"beta_building",
       reference ? nlohmann::ordered_json(fusion::hausdorff_distance(out, *reference, {0.25}))
                 : nlohmann::ordered_json()},
      {"expected_fuse", expected_fuse},
      {"fused_as_expected", fused_as_expected},
      {"expected_reject", expected_reject},
      {"rejected_as_expected", rejected_as_expected},
      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  report["components"] = std::move(jr);
  if (!a.report.empty()) {
    std::ofstream rf(a.report, std::ios::binary);
    rf << report.dump(2) << '\n';
    if (!rf) {
      std::cerr << a.report << ": error: cannot write the report\n";
      return kExitInputError;
    }
  }
  std::cout << "fused " << fused << " of " << results.size() << " placements (" << rejected
            << " rejected, " << failed << " failed); gamma "
            << format_double(std::round(gamma * 1000) / 1000) << "; wrote " << a.out << "\n";
  return kExitOk;
}

}  // namespace

void add_fuse_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<FuseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fuse",
      "Fuse every placement of one building into its mesh (the SemanticMesh method), one after "
      "another, and write the fused mesh with semantic groups and a report.");
  cmd->add_option("--mesh", a->mesh,
                  "the building's mesh (.obj, .ply, .off); its frame comes from the file")
      ->required();
  cmd->add_option("--placements", a->placements, "placements (GeoJSON, in the frame's CRS)")
      ->required();
  cmd->add_option("--building", a->building,
                  "use the placements of this building id (default: those on the mesh)");
  cmd->add_option("--library", a->library,
                  "component library folder (default: ../components beside the mesh's folder)");
  cmd->add_option("--out", a->out, "the fused mesh (.obj, or .glb with feature metadata)")
      ->required();
  cmd->add_option("--report", a->report, "write the report (JSON) here");
  cmd->add_option("--frames", a->frames,
                  "deformation frames: auto (from rim roughness), surface or component")
      ->capture_default_str();
  cmd->add_option("--origin", a->origin, "override the frame origin X,Y,Z of the mesh");
  cmd->add_option(
      "--reference", a->reference,
      "exact reference model (e.g. reference/<id>.obj of a synthetic district): adds beta "
      "(Hausdorff, metres) per component and for the building to the report");
  cmd->add_option("--max-distance", a->max_distance,
                  "without --building: placements within this many metres of the mesh are used")
      ->capture_default_str();
  cmd->callback([a, &exit_code] { exit_code = run_fuse(*a); });
}

}  // namespace semanticmesh::pipeline
