// `semanticmesh split --tiles DIR --footprints F --out DIR`: one mesh per building from a
// tile set, plus each tile's remainder and an account of where every face went - what
// the district job hands to fusion, written out for inspection.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "run_report.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/pipeline/cli.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/split.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

struct SplitArgs {
  std::string tiles, footprints, out, id_field = "id", layer, srs, origin;
  int lod = -1;
  tiling::SplitOptions options;
};

int run_split(const SplitArgs& a) {
  const auto start = std::chrono::steady_clock::now();
  Result<TilesetInput> input = open_tileset_input({a.tiles, a.srs, a.origin, a.lod});
  print_diagnostics(input.diagnostics);
  if (!input) return kExitInputError;
  print_diagnostics(input->tile_errors);
  const io::TileSetLayout* layout = &input->layout;
  io::FootprintReadOptions fo;
  fo.id_field = a.id_field;
  fo.layer = a.layer;
  Result<FootprintSet> read = io::read_footprints(a.footprints, fo);
  print_diagnostics(read.diagnostics);
  if (!read) return kExitInputError;
  Result<FootprintSet> footprints = tiling::footprints_in_frame(*read, layout->frame);
  print_diagnostics(footprints.diagnostics);
  if (!footprints) return kExitInputError;

  std::optional<MeshSoup>& single_mesh = input->single_mesh;
  const std::vector<tiling::TileExtent>& extents = input->extents;
  const std::vector<std::string>& unreadable = input->unreadable;
  ordered_json failed = ordered_json::array();
  std::error_code ec;
  fs::create_directories(fs::path(a.out) / "buildings", ec);
  fs::create_directories(fs::path(a.out) / "remainder", ec);
  if (ec) {
    std::cerr << a.out << ": error: cannot create the output folders: " << ec.message() << "\n";
    return kExitInputError;
  }
  tiling::Splitter splitter(layout->frame, footprints->footprints, extents, a.options);
  ordered_json buildings = ordered_json::array(), tiles = ordered_json::array();
  bool write_failed = false;
  size_t written = 0;
  auto write_building = [&](const tiling::SplitBuilding& b) {
    const fs::path path = fs::path(a.out) / "buildings" / (file_stem(b.id) + ".obj");
    io::ObjWriteOptions wo;
    wo.comment = "building " + b.id + " split from " + a.tiles + " by semanticmesh split";
    const Diagnostics d = io::write_obj(b.mesh, path, wo);
    print_diagnostics(d);
    write_failed = write_failed || d.has_errors();
    ++written;
    buildings.push_back(
        {{"id", b.id},
         {"file", fs::relative(path, a.out).generic_string()},
         {"complete", b.complete},
         {"tiles", b.tiles},
         {"faces", b.faces},
         {"area", b.area},
         {"seam_vertices_welded", b.seam_vertices_welded},
         {"faces_collapsed_by_weld", b.faces_collapsed},
         {"origin", {b.mesh.frame->origin[0], b.mesh.frame->origin[1], b.mesh.frame->origin[2]}}});
  };
  const std::vector<size_t> order = splitter.visit_order();
  for (size_t step = 0; step < order.size(); ++step) {
    const size_t k = order[step];
    const io::TileFiles& tile = layout->tiles[k];
    if (!single_mesh && !unreadable[k].empty()) {  // said above
      failed.push_back(tile.name);
      for (const tiling::SplitBuilding& b : splitter.skip_tile(k))
        write_building(b);
      continue;
    }
    Result<MeshSoup> mesh =
        single_mesh ? make_result(std::move(*single_mesh), {}) : read_tile(tile);
    print_diagnostics(mesh.diagnostics);
    if (!mesh) {
      failed.push_back(tile.name);
      for (const tiling::SplitBuilding& b : splitter.skip_tile(k))
        write_building(b);
      continue;
    }
    tiling::TileOutput out = splitter.add_tile(k, *mesh);
    out.remainder.frame = layout->frame;
    const fs::path rest = fs::path(a.out) / "remainder" / (file_stem(tile.name) + ".obj");
    const Diagnostics d = io::write_obj(out.remainder, rest);
    print_diagnostics(d);
    write_failed = write_failed || d.has_errors();
    tiles.push_back(run_report::account_json(out.account));
    for (const tiling::SplitBuilding& b : out.released)
      write_building(b);
    std::cerr << "split: " << step + 1 << "/" << order.size() << " tiles, " << written
              << " buildings written, " << splitter.waiting() << " waiting\n";
  }
  for (const tiling::SplitBuilding& b : splitter.finish()) {
    std::cerr << "warning: building " << b.id
              << " is incomplete: a tile under it could not be read\n";
    write_building(b);
  }

  ordered_json report;
  report["inputs"] = {
      {"tiles", a.tiles},
      {"footprints", a.footprints},
      {"srs", to_string(layout->frame.crs)},
      {"srs_origin", {layout->frame.origin[0], layout->frame.origin[1], layout->frame.origin[2]}},
      {"tolerance", a.options.tolerance},
      {"piece_share", a.options.piece_share},
      {"weld_tolerance", a.options.weld_tolerance}};
  report["totals"] = {
      {"tiles", layout->tiles.size()},
      {"tiles_failed", failed.size()},
      {"footprints", footprints->footprints.size()},
      {"buildings", written},
      {"footprints_without_faces", splitter.empty_footprints()},
      {"max_buildings_waiting", splitter.max_waiting()},
      {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  report["failed_tiles"] = failed;
  report["buildings"] = std::move(buildings);
  report["tiles"] = std::move(tiles);
  const fs::path report_path = fs::path(a.out) / "split.json";
  std::ofstream rf(report_path, std::ios::binary);
  rf << report.dump(2) << '\n';
  if (!rf) {
    std::cerr << report_path.string() << ": error: cannot write the report\n";
    return kExitInputError;
  }
  std::cout << "split " << layout->tiles.size() - failed.size() << " of " << layout->tiles.size()
            << " tiles into " << written << " buildings (" << splitter.empty_footprints().size()
            << " footprints without faces); wrote " << a.out << "\n";
  return failed.empty() && !write_failed ? kExitOk : kExitInputError;
}

}  // namespace

void add_split_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<SplitArgs>();
  CLI::App* cmd = app.add_subcommand(
      "split",
      "Split a tile set into one mesh per building footprint (welded across tile seams) "
      "plus each tile's remainder, and account for every face in split.json.");
  cmd->add_option("--tiles", a->tiles,
                  "tile set folder (ContextCapture: metadata.xml, Data/Tile_*/), or one mesh "
                  "file (.obj, .ply, .off) with --srs and --origin")
      ->required();
  cmd->add_option("--footprints", a->footprints,
                  "building footprints: any OGR vector source (GeoPackage, GeoJSON, "
                  "Shapefile) in any CRS")
      ->required();
  cmd->add_option("--out", a->out, "output folder: buildings/, remainder/, split.json")->required();
  cmd->add_option("--id-field", a->id_field, "the footprints' id field")->capture_default_str();
  cmd->add_option("--layer", a->layer, "the footprints' layer (default: the first)");
  cmd->add_option("--srs", a->srs, "a single mesh's CRS: EPSG:n, ENU:lat,lon or WKT");
  cmd->add_option("--origin", a->origin, "a single mesh's SRSOrigin X,Y,Z (default 0,0,0)");
  cmd->add_option("--lod", a->lod,
                  "read each tile's level-of-detail children _L<n>_ instead of its root OBJ");
  cmd->add_option("--tolerance", a->options.tolerance,
                  "metres a face may lie outside its footprint and still belong to it")
      ->capture_default_str();
  cmd->add_option("--weld", a->options.weld_tolerance,
                  "metres: vertices of neighbouring tiles closer than this are merged")
      ->capture_default_str();
  cmd->callback([a, &exit_code] { exit_code = run_split(*a); });
}

}  // namespace semanticmesh::pipeline
