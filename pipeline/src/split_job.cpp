// `semanticmesh split`'s job (split_job.hpp).

#include "semanticmesh/pipeline/split_job.hpp"

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "run_report.hpp"
#include "semanticmesh/io/durable_file.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/text_file.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/split.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// The split of one tile set, tile by tile in the Splitter's visit order, each building
// written as it is completed; split.json at the end.
class SplitRun {
 public:
  SplitRun(const SplitJobOptions& a, TilesetInput& input, const FootprintSet& footprints)
      : a_(a),
        input_(input),
        layout_(input.layout),
        footprints_(footprints),
        splitter_(layout_.frame, footprints.footprints, input.extents, a.split) {}

  void run() {
    const std::vector<size_t> order = splitter_.visit_order();
    for (size_t step = 0; step < order.size(); ++step) {
      if (!split_tile(order[step])) continue;
      a_.events.note("split: " + std::to_string(step + 1) + "/" + std::to_string(order.size()) +
                     " tiles, " + std::to_string(written_) + " buildings written, " +
                     std::to_string(splitter_.waiting()) + " waiting");
    }
    for (const tiling::SplitBuilding& b : splitter_.finish()) {
      a_.events.say(
          Diagnostic{Severity::Warning, "", 0,
                     "building " + b.id + " is incomplete: a tile under it could not be read"});
      write_building(b);
    }
  }

  // split.json: the inputs, the totals, and every building and tile's account.
  bool write_report(double seconds) {
    ordered_json report;
    const LocalFrame& frame = layout_.frame;
    report["inputs"] = {{"tiles", a_.tiles.tiles},
                        {"footprints", a_.footprints},
                        {"srs", to_string(frame.crs)},
                        {"srs_origin", {frame.origin[0], frame.origin[1], frame.origin[2]}},
                        {"tolerance", a_.split.tolerance},
                        {"piece_share", a_.split.piece_share},
                        {"weld_tolerance", a_.split.weld_tolerance}};
    report["totals"] = {{"tiles", layout_.tiles.size()},
                        {"tiles_failed", failed_.size()},
                        {"footprints", footprints_.footprints.size()},
                        {"buildings", written_},
                        {"footprints_without_faces", splitter_.empty_footprints()},
                        {"max_buildings_waiting", splitter_.max_waiting()},
                        {"seconds", seconds}};
    report["failed_tiles"] = failed_;
    report["buildings"] = std::move(buildings_);
    report["tiles"] = std::move(tiles_);
    const Diagnostics d =
        io::write_text_file(fs::path(a_.out) / "split.json", report.dump(2) + "\n");
    a_.events.say(d);
    return !d.has_errors();
  }

  SplitJobSummary summary() const {
    SplitJobSummary s;
    s.tiles = layout_.tiles.size();
    s.tiles_read = layout_.tiles.size() - failed_.size();
    s.buildings = written_;
    s.footprints_without_faces = splitter_.empty_footprints().size();
    s.status = failed_.empty() && !write_failed_ ? JobStatus::Complete : JobStatus::Incomplete;
    return s;
  }

 private:
  // A tile: its remainder written and its completed buildings; an unreadable one skipped
  // (false).
  bool split_tile(size_t k) {
    const io::TileFiles& tile = layout_.tiles[k];
    std::optional<MeshSoup>& single_mesh = input_.single_mesh;
    if (!single_mesh && !input_.unreadable[k].empty()) {  // said when the input was opened
      skip(k);
      return false;
    }
    Result<MeshSoup> mesh =
        single_mesh ? make_result(std::move(*single_mesh), {}) : read_tile(input_, k);
    a_.events.say(mesh.diagnostics);
    if (!mesh) {
      skip(k);
      return false;
    }
    // Read only in part (cut short): split what is there, as `run` does; its buildings are
    // incomplete and the tile is listed with the failed ones.
    if (mesh.diagnostics.worst_loss() == Lost::Geometry) {
      failed_.push_back(tile.name);
      splitter_.mark_incomplete(k);
    }
    tiling::TileOutput out = splitter_.add_tile(k, *mesh);
    out.remainder.frame = layout_.frame;
    const fs::path rest = fs::path(a_.out) / "remainder" / (file_stem(tile.name) + ".obj");
    const Diagnostics d = io::write_obj(out.remainder, rest);
    a_.events.say(d);
    write_failed_ = write_failed_ || d.has_errors();
    tiles_.push_back(run_report::account_json(out.account));
    for (const tiling::SplitBuilding& b : out.released)
      write_building(b);
    return true;
  }

  void skip(size_t k) {
    failed_.push_back(layout_.tiles[k].name);
    for (const tiling::SplitBuilding& b : splitter_.skip_tile(k))
      write_building(b);
  }

  void write_building(const tiling::SplitBuilding& b) {
    const fs::path path = fs::path(a_.out) / "buildings" / (file_stem(b.id) + ".obj");
    io::ObjWriteOptions wo;
    wo.comment = "building " + b.id + " split from " + a_.tiles.tiles + " by semanticmesh split";
    const Diagnostics d = io::write_obj(b.mesh, path, wo);
    a_.events.say(d);
    write_failed_ = write_failed_ || d.has_errors();
    ++written_;
    const Vec3& o = b.mesh.frame->origin;
    buildings_.push_back({{"id", b.id},
                          {"file", fs::relative(path, a_.out).generic_string()},
                          {"complete", b.complete},
                          {"tiles", b.tiles},
                          {"faces", b.faces},
                          {"area", b.area},
                          {"seam_vertices_welded", b.seam_vertices_welded},
                          {"faces_collapsed_by_weld", b.faces_collapsed},
                          {"origin", {o[0], o[1], o[2]}}});
  }

  const SplitJobOptions& a_;
  TilesetInput& input_;
  const io::TileSetLayout& layout_;
  const FootprintSet& footprints_;
  tiling::Splitter splitter_;
  ordered_json failed_ = ordered_json::array(), buildings_ = ordered_json::array(),
               tiles_ = ordered_json::array();
  bool write_failed_ = false;
  size_t written_ = 0;
};

}  // namespace

SplitJobSummary run_split_job(const SplitJobOptions& a) {
  const JobEvents& events = a.events;
  const auto start = std::chrono::steady_clock::now();
  Result<TilesetInput> input = open_tileset_input(a.tiles);
  events.say(input.diagnostics);
  if (!input) return {};
  events.say(input->tile_errors);
  io::FootprintReadOptions fo;
  fo.id_field = a.id_field;
  fo.layer = a.layer;
  Result<FootprintSet> read = io::read_footprints(a.footprints, fo);
  events.say(read.diagnostics);
  if (!read) return {};
  Result<FootprintSet> footprints = tiling::footprints_in_frame(*read, input->layout.frame);
  events.say(footprints.diagnostics);
  if (!footprints) return {};
  Diagnostics folders = io::create_folders(fs::path(a.out) / "buildings");
  if (!folders.has_errors()) folders = io::create_folders(fs::path(a.out) / "remainder");
  if (folders.has_errors()) {
    events.say(folders);
    return {};
  }
  SplitRun run(a, *input, *footprints);
  run.run();
  if (!run.write_report(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()))
    return {};
  return run.summary();
}

}  // namespace semanticmesh::pipeline
