// `semanticmesh run`: the district job - tiles in, fused buildings out, every placement
// accounted for in report.json and components.csv; resumable after a crash.

#include <iostream>

#include "commands.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/pipeline/cli.hpp"
#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::pipeline {
namespace {

struct RunArgs {
  RunOptions options;
  std::string frames = "auto", formats = "obj";
};

int run_run(RunArgs a) {
  if (a.frames == "auto")
    a.options.fuse.frames = fusion::FuseOptions::Frames::Auto;
  else if (a.frames == "surface")
    a.options.fuse.frames = fusion::FuseOptions::Frames::Surface;
  else if (a.frames == "component")
    a.options.fuse.frames = fusion::FuseOptions::Frames::Component;
  else {
    std::cerr << "error: --frames must be auto, surface or component\n";
    return kExitUsageError;
  }
  a.options.obj = a.options.glb = a.options.tiles3d = false;
  for (std::string_view f : split(a.formats, ",")) {
    if (f == "obj")
      a.options.obj = true;
    else if (f == "glb")
      a.options.glb = true;
    else if (f == "3dtiles")
      a.options.glb = a.options.tiles3d = true;  // tileset.json points at the GLBs
    else {
      std::cerr << "error: --formats takes obj, glb and 3dtiles, comma-separated; got '"
                << std::string(f) << "'\n";
      return kExitUsageError;
    }
  }
  if (a.options.threads < 0) {
    std::cerr << "error: --threads must be 0 (all cores) or more\n";
    return kExitUsageError;
  }
  return run_district_job(a.options);
}

}  // namespace

void add_run_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<RunArgs>();
  RunOptions& o = a->options;
  CLI::App* cmd = app.add_subcommand(
      "run",
      "The district job: split the tile set by footprints, fuse every placement into its "
      "building, write the buildings, each tile's remainder, report.json and "
      "components.csv. Resumable (--resume) after a crash.");
  cmd->add_option("--tiles", o.tiles.tiles,
                  "tile set folder (ContextCapture: metadata.xml, Data/Tile_*/), or one mesh "
                  "file with --srs and --origin")
      ->required();
  cmd->add_option("--footprints", o.footprints, "building footprints (any OGR source, any CRS)")
      ->required();
  cmd->add_option("--placements", o.placements,
                  "component placements (GeoJSON; centres in its CRS, default the tile set's)")
      ->required();
  cmd->add_option("--library", o.library, "component library folder (default: the shipped one)");
  cmd->add_option("--out", o.out,
                  "output folder: buildings/, remainder/, report.json, "
                  "components.csv, journal.jsonl")
      ->required();
  cmd->add_option("--threads", o.threads,
                  "worker threads (0: all cores); outputs do not depend on it")
      ->capture_default_str();
  cmd->add_flag("--resume", o.resume,
                "finish an interrupted run in --out: what its journal says is done is kept");
  cmd->add_option("--formats", a->formats,
                  "outputs, comma-separated: obj, glb (per building and remainder tile, with "
                  "feature metadata), 3dtiles (tileset.json over the GLBs; implies glb)")
      ->capture_default_str();
  cmd->add_option("--frames", a->frames, "deformation frames: auto, surface or component")
      ->capture_default_str();
  cmd->add_option("--id-field", o.id_field, "the footprints' id field")->capture_default_str();
  cmd->add_option("--layer", o.layer, "the footprints' layer (default: the first)");
  cmd->add_option("--srs", o.tiles.srs, "a single mesh's CRS: EPSG:n, ENU:lat,lon or WKT");
  cmd->add_option("--origin", o.tiles.origin, "a single mesh's SRSOrigin X,Y,Z");
  cmd->add_option("--lod", o.tiles.lod, "read each tile's _L<n>_ children instead of its root OBJ");
  cmd->add_option("--tolerance", o.split.tolerance,
                  "metres a face may lie outside its footprint and still belong to it")
      ->capture_default_str();
  cmd->callback([a, &exit_code] { exit_code = run_run(*a); });
}

}  // namespace semanticmesh::pipeline
