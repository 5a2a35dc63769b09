// `semanticmesh split`'s job (split_job.hpp).

#include "semanticmesh/pipeline/split_job.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_report.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/split.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

SplitJobSummary run_split_job(const SplitJobOptions& a) {
  const JobEvents& events = a.events;
  SplitJobSummary summary;
  const auto start = std::chrono::steady_clock::now();
  Result<TilesetInput> input = open_tileset_input(a.tiles);
  events.say(input.diagnostics);
  if (!input) return summary;
  events.say(input->tile_errors);
  const io::TileSetLayout* layout = &input->layout;
  io::FootprintReadOptions fo;
  fo.id_field = a.id_field;
  fo.layer = a.layer;
  Result<FootprintSet> read = io::read_footprints(a.footprints, fo);
  events.say(read.diagnostics);
  if (!read) return summary;
  Result<FootprintSet> footprints = tiling::footprints_in_frame(*read, layout->frame);
  events.say(footprints.diagnostics);
  if (!footprints) return summary;

  std::optional<MeshSoup>& single_mesh = input->single_mesh;
  const std::vector<tiling::TileExtent>& extents = input->extents;
  const std::vector<std::string>& unreadable = input->unreadable;
  ordered_json failed = ordered_json::array();
  std::error_code ec;
  fs::create_directories(fs::path(a.out) / "buildings", ec);
  fs::create_directories(fs::path(a.out) / "remainder", ec);
  if (ec) {
    events.error(a.out, "cannot create the output folders: " + ec.message());
    return summary;
  }
  tiling::Splitter splitter(layout->frame, footprints->footprints, extents, a.split);
  ordered_json buildings = ordered_json::array(), tiles = ordered_json::array();
  bool write_failed = false;
  size_t written = 0;
  auto write_building = [&](const tiling::SplitBuilding& b) {
    const fs::path path = fs::path(a.out) / "buildings" / (file_stem(b.id) + ".obj");
    io::ObjWriteOptions wo;
    wo.comment = "building " + b.id + " split from " + a.tiles.tiles + " by semanticmesh split";
    const Diagnostics d = io::write_obj(b.mesh, path, wo);
    events.say(d);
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
    events.say(mesh.diagnostics);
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
    events.say(d);
    write_failed = write_failed || d.has_errors();
    tiles.push_back(run_report::account_json(out.account));
    for (const tiling::SplitBuilding& b : out.released)
      write_building(b);
    events.note("split: " + std::to_string(step + 1) + "/" + std::to_string(order.size()) +
                " tiles, " + std::to_string(written) + " buildings written, " +
                std::to_string(splitter.waiting()) + " waiting");
  }
  for (const tiling::SplitBuilding& b : splitter.finish()) {
    events.say(
        Diagnostic{Severity::Warning, "", 0,
                   "building " + b.id + " is incomplete: a tile under it could not be read"});
    write_building(b);
  }

  ordered_json report;
  report["inputs"] = {
      {"tiles", a.tiles.tiles},
      {"footprints", a.footprints},
      {"srs", to_string(layout->frame.crs)},
      {"srs_origin", {layout->frame.origin[0], layout->frame.origin[1], layout->frame.origin[2]}},
      {"tolerance", a.split.tolerance},
      {"piece_share", a.split.piece_share},
      {"weld_tolerance", a.split.weld_tolerance}};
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
    events.error(report_path.string(), "cannot write the report");
    return summary;
  }
  summary.tiles = layout->tiles.size();
  summary.tiles_read = layout->tiles.size() - failed.size();
  summary.buildings = written;
  summary.footprints_without_faces = splitter.empty_footprints().size();
  summary.status = failed.empty() && !write_failed ? JobStatus::Complete : JobStatus::Incomplete;
  return summary;
}

}  // namespace semanticmesh::pipeline
