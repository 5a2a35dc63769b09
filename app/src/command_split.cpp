// `semanticmesh split --tiles DIR --footprints F --out DIR`: one mesh per building from a
// tile set, plus each tile's remainder and an account of where every face went - what
// the district job hands to fusion, written out for inspection.

#include "commands.hpp"
#include "job_printer.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/pipeline/split_job.hpp"
#include "tileset_options.hpp"

namespace semanticmesh::app {
namespace {

int run_split(pipeline::SplitJobOptions a) {
  JobPrinter printer;
  a.events = printer.events(/*quiet=*/false);
  const pipeline::SplitJobSummary s = pipeline::run_split_job(a);
  if (s.status == pipeline::JobStatus::NotRun) return kExitInputError;
  std::cout << "split " << s.tiles_read << " of " << s.tiles << " tiles into " << s.buildings
            << " buildings (" << s.footprints_without_faces << " footprints without faces); wrote "
            << a.out << "\n";
  return s.status == pipeline::JobStatus::Complete ? kExitOk : kExitInputError;
}

}  // namespace

void add_split_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<pipeline::SplitJobOptions>();
  CLI::App* cmd = app.add_subcommand(
      "split",
      "Split a tile set into one mesh per building footprint (welded across tile seams) "
      "plus each tile's remainder, and account for every face in split.json.");
  add_tileset_options(*cmd, a->tiles);
  cmd->add_option("--footprints", a->footprints,
                  "building footprints: any OGR vector source (GeoPackage, GeoJSON, "
                  "Shapefile) in any CRS")
      ->required();
  cmd->add_option("--out", a->out, "output folder: buildings/, remainder/, split.json")->required();
  cmd->add_option("--id-field", a->id_field, "the footprints' id field")->capture_default_str();
  cmd->add_option("--layer", a->layer, "the footprints' layer (default: the first)");
  cmd->add_option("--tolerance", a->split.tolerance,
                  "metres a face may lie outside its footprint and still belong to it")
      ->capture_default_str();
  cmd->add_option("--weld", a->split.weld_tolerance,
                  "metres: vertices of neighbouring tiles closer than this are merged")
      ->capture_default_str();
  cmd->callback([a, &exit_code] { exit_code = run_split(*a); });
}

}  // namespace semanticmesh::app
