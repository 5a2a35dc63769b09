// `semanticmesh synth --out DIR ...`: the synthetic district with exact ground truth.

#include <iostream>

#include "commands.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/synth/district.hpp"

namespace semanticmesh::app {
namespace {

struct SynthArgs {
  std::string out;
  synth::SynthOptions options;
  std::string crs = "EPSG:32650";
  std::string origin = "512000,3456000";
  std::string footprint_crs;
  std::string facade_kinds = "planar,curved,noisy";
};

int run_synth(const SynthArgs& a) {
  synth::SynthOptions o = a.options;
  Result<Crs> crs = parse_crs(a.crs);
  if (!crs) {
    print_diagnostics(crs.diagnostics);
    return kExitUsageError;
  }
  o.crs = *crs;
  const auto xy = split(a.origin, ", ");
  if (xy.size() != 2 || !parse_double(xy[0], o.origin[0]) || !parse_double(xy[1], o.origin[1])) {
    std::cerr << "error: --origin expects X,Y (two numbers in the CRS), got '" << a.origin << "'\n";
    return kExitUsageError;
  }
  if (!a.footprint_crs.empty()) {
    Result<Crs> f = parse_crs(a.footprint_crs);
    if (!f) {
      print_diagnostics(f.diagnostics);
      return kExitUsageError;
    }
    o.footprint_crs = *f;
  }
  Result<std::vector<synth::FacadeKind>> kinds = synth::parse_facade_kinds(a.facade_kinds);
  if (!kinds) {
    print_diagnostics(kinds.diagnostics);
    return kExitUsageError;
  }
  o.facade_kinds = *kinds;
  o.progress = [](const std::string& line) { std::cerr << "synth: " << line << "\n"; };
  Result<synth::SynthSummary> r = synth::write_district(a.out, o);
  print_diagnostics(r.diagnostics);
  if (!r) return kExitInputError;
  std::cout << "wrote " << r->buildings << " buildings (" << r->buildings_on_several_tiles
            << " on several tiles), " << r->tiles << " tiles, " << r->placements << " placements ("
            << r->bad_placements << " bad) to " << a.out << "\n";
  return kExitOk;
}

}  // namespace

void add_synth_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth",
      "Write a synthetic photogrammetric district with exact ground truth: a tile set "
      "(ContextCapture layout), footprints, placements, the component library, each "
      "building's mesh and its reference model.");
  cmd->add_option("--out", a->out, "output folder (new, empty, or an earlier synth output)")
      ->required();
  cmd->add_option("--buildings", a->options.buildings, "number of buildings")
      ->capture_default_str();
  cmd->add_option("--seed", a->options.seed, "random seed: the same seed gives the same bytes")
      ->capture_default_str();
  cmd->add_option("--tile-size", a->options.tile_size, "tile edge in metres")
      ->capture_default_str();
  cmd->add_option("--crs", a->crs, "the tile set's CRS (projected, metres): EPSG:n or WKT")
      ->capture_default_str();
  cmd->add_option("--origin", a->origin, "SRSOrigin X,Y in the CRS")->capture_default_str();
  cmd->add_option("--footprint-crs", a->footprint_crs,
                  "write the footprints in this CRS instead (reprojected), e.g. EPSG:4326");
  cmd->add_option("--facade-kinds", a->facade_kinds,
                  "the facade kinds buildings may have, comma-separated: planar, curved, noisy, "
                  "photogrammetric (curved needs arc walls, planar and noisy straight ones)")
      ->capture_default_str();
  cmd->add_option("--bad-placements", a->options.bad_placements,
                  "add this fraction of deliberately bad placements (expect: reject)")
      ->capture_default_str();
  cmd->add_option("--threads", a->options.threads,
                  "worker threads (0: all cores); output does not depend on it")
      ->capture_default_str();
  cmd->callback([a, &exit_code] { exit_code = run_synth(*a); });
}

}  // namespace semanticmesh::app
