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

#include "building_options.hpp"
#include "commands.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/pipeline/component_record.hpp"
#include "semanticmesh/pipeline/glb_output.hpp"
#include "texture_option.hpp"

namespace semanticmesh::app {
namespace {

namespace fs = std::filesystem;

struct FuseArgs {
  pipeline::BuildingInputArgs input;
  std::string out, report;
  fusion::FuseOptions::Texture texture = fusion::FuseOptions::Texture::Photo;
};

int run_fuse(const FuseArgs& args) {
  const auto start = std::chrono::steady_clock::now();
  const pipeline::BuildingInputArgs& a = args.input;
  int status = kExitOk;
  std::optional<pipeline::BuildingInput> loaded = load_building_input(a, status);
  if (!loaded) return status;
  pipeline::BuildingInput& in = *loaded;
  Mesh& mesh = in.mesh;
  const std::optional<MeshSoup>& reference = in.reference;
  const size_t input_faces = in.input_faces;
  fusion::BuildingFuseOptions bo;
  bo.fuse.frames = in.frames;
  bo.fuse.texture = args.texture;
  bo.building = a.building;
  bo.max_distance = a.max_distance;
  const fusion::BuildingFuseResult fused_building =
      fusion::fuse_building(mesh, in.local, in.library, bo);
  const std::vector<fusion::ComponentResult>& results = fused_building.components;
  std::vector<const Placement*> used;
  for (size_t i : fused_building.placement)
    used.push_back(&in.placements.placements[i]);
  const size_t library_faces = fused_building.library_faces_fused;

  MeshSoup out = to_soup(mesh);
  fusion::group_surfaces_by_normal(out);
  const TopologyReport topo = analyze_topology(out);
  const fusion::QualityStats quality = fusion::triangle_quality_stats(out);
  io::ObjWriteOptions w;
  w.comment = "fused by semanticmesh fuse from " + fs::path(a.mesh).filename().string();
  const std::string& out_path = args.out;
  std::error_code ec;
  if (fs::path(out_path).has_parent_path())
    fs::create_directories(fs::path(out_path).parent_path(), ec);
  std::map<std::string, std::string> component_of_group;
  for (const auto& r : results) {
    if (r.status == fusion::ComponentResult::Status::Fused)
      component_of_group[r.group] = r.component;
  }
  const Diagnostics written =
      fs::path(out_path).extension() == ".glb"
          ? pipeline::write_glb_file(
                out, out_path, a.building.empty() ? fs::path(a.mesh).stem().string() : a.building,
                component_of_group)
          : io::write_obj(out, out_path, w);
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
    if (r.status == fusion::ComponentResult::Status::Fused && r.intact) alpha_sum += r.quality;
    rejected += r.status == fusion::ComponentResult::Status::Rejected;
    failed += r.status == fusion::ComponentResult::Status::Failed;
    if (used[i]->expect == "fuse") {
      ++expected_fuse;
      fused_as_expected += r.status == fusion::ComponentResult::Status::Fused;
    } else if (used[i]->expect == "reject") {
      ++expected_reject;
      rejected_as_expected += r.status != fusion::ComponentResult::Status::Fused;
    }
    nlohmann::ordered_json j = pipeline::component_fields(r, *used[i]);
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
                      {"library", in.library_dir},
                      {"building", a.building},
                      {"origin", {in.origin[0], in.origin[1], in.origin[2]}},
                      {"frames", a.frames},
                      {"component_texture", fusion::texture_name(args.texture)}};
  report["input_mesh"] = {
      {"faces", input_faces}, {"border_loops", in.input_loops}, {"repair", in.repair.summary()}};
  report["output_mesh"] = {{"file", out_path},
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
  if (!args.report.empty()) {
    std::ofstream rf(args.report, std::ios::binary);
    rf << report.dump(2) << '\n';
    if (!rf) {
      std::cerr << args.report << ": error: cannot write the report\n";
      return kExitInputError;
    }
  }
  std::cout << "fused " << fused << " of " << results.size() << " placements (" << rejected
            << " rejected, " << failed << " failed); gamma "
            << format_double(std::round(gamma * 1000) / 1000) << "; wrote " << out_path << "\n";
  return kExitOk;
}

}  // namespace

void add_fuse_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<FuseArgs>();
  CLI::App* cmd = app.add_subcommand(
      "fuse",
      "Fuse every placement of one building into its mesh (the SemanticMesh method), one after "
      "another, and write the fused mesh with semantic groups and a report.");
  add_building_input_options(*cmd, a->input);
  add_component_texture_option(*cmd, a->texture);
  cmd->add_option("--out", a->out, "the fused mesh (.obj, or .glb with feature metadata)")
      ->required();
  cmd->add_option("--report", a->report, "write the report (JSON) here");
  cmd->add_option(
      "--reference", a->input.reference,
      "exact reference model (e.g. reference/<id>.obj of a synthetic district): adds beta "
      "(Hausdorff, metres) per component and for the building to the report");
  cmd->callback([a, &exit_code] { exit_code = run_fuse(*a); });
}

}  // namespace semanticmesh::app
