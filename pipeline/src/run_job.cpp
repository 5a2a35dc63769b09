#include "run_job.hpp"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/flow_graph.h>
#include <oneapi/tbb/info.h>
#include <oneapi/tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "commands.hpp"
#include "component_record.hpp"
#include "glb_output.hpp"
#include "injected_failures.hpp"
#include "inputs_meet.hpp"
#include "journal.hpp"
#include "out_lock.hpp"
#include "parts.hpp"
#include "progress.hpp"
#include "run_report.hpp"
#include "semanticmesh/core/repair.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/durable_file.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/io/tileset_json.hpp"
#include "semanticmesh/io/tileset_metadata.hpp"
#include "semanticmesh/pipeline/cli.hpp"
#include "semanticmesh/pipeline/district_job.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/tiling/enu_anchor.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "texture_option.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;
namespace flow = oneapi::tbb::flow;
using nlohmann::ordered_json;

// A building's or a remainder's files (stem.obj, .mtl, .glb and their .part files), after
// one of them could not be written.
void remove_outputs(const fs::path& stem) {
  std::error_code ec;
  for (const char* ext : {".obj", ".mtl", ".glb"}) {
    fs::remove(stem.string() + ext, ec);
    fs::remove(stem.string() + ext + ".part", ec);
  }
}

struct TileMsg {
  size_t seq = 0, tile = 0;
  bool skip = false;  // resumed: nothing of it is needed any more
};

struct LoadedTile {
  size_t seq = 0, tile = 0;
  bool skip = false;
  std::optional<MeshSoup> mesh;  // absent: skipped, or it could not be read
  Diagnostics diagnostics;
  double seconds = 0;
  // What reading it lost (Geometry also when nothing could be read) and why.
  Lost lost = Lost::Nothing;
  std::string reason;
};

const char* loss_name(const LoadedTile& t) {
  return !t.mesh                      ? "everything"
         : t.lost == Lost::Geometry   ? "geometry"
         : t.lost == Lost::Appearance ? "appearance"
                                      : "nothing";
}

// A tile's reading as a loss: an error loses all of it, a warning what it says.
void note_loss(LoadedTile& t) {
  for (const Diagnostic& d : t.diagnostics) {
    const Lost lost = d.severity == Severity::Error ? Lost::Geometry : d.lost;
    if (lost > t.lost) {
      t.lost = lost;
      t.reason = format(d);
    }
  }
}

// The index of the tile named `name` (layouts are sorted by name).
size_t tile_index(const io::TileSetLayout& layout, const std::string& name) {
  const auto it =
      std::lower_bound(layout.tiles.begin(), layout.tiles.end(), name,
                       [](const io::TileFiles& t, const std::string& n) { return t.name < n; });
  return static_cast<size_t>(it - layout.tiles.begin());
}

// A tile's share of the limiter: returned once every building it released is written.
struct TileToken {
  std::atomic<size_t> pending{0};
};

struct BuildingJob {
  tiling::SplitBuilding building;
  int32_t footprint = kNone;
  std::shared_ptr<TileToken> token;
};

struct BuildingDone {
  MeshSoup mesh;
  ordered_json record;
  size_t components = 0;
  bool written = false;
  std::shared_ptr<TileToken> token;
  std::string internal_error;  // an exception its fusion let out (the run is incomplete)
};

// Everything the graph's nodes share. Read-only after setup except where a mutex says.
struct Job {
  const RunOptions& o;
  const DistrictInputs& in;
  const Selection& selection;                        // what this run reads and writes
  std::set<std::string> done_buildings, done_tiles;  // from the journal (resume)

  std::mutex mutex;  // guards everything below
  std::optional<Journal> journal;
  // This run's own tiles not read, or not all of them: {"tile", "lost", "reason"}.
  std::vector<ordered_json> tile_problems;
  std::vector<size_t> failed_reads;     // every tile it lost geometry of (own or extra)
  std::map<std::string, bool> adopted;  // OUT/textures/...: copied, or left out (broken)
  bool write_failed = false;
  // Fused but not written: id -> the building's record with "write_error" (the first).
  std::map<std::string, ordered_json> unwritten;
  std::vector<std::string> unwritten_tiles;  // remainders not written
  Diagnostics diagnostics;

  // Set by the (serial) split node before the buildings on a tile are released, read by
  // the fuse nodes after: per tile, the appearance it lost ("file: warning: ..."); per
  // footprint, the first tile that lost geometry under it, with the reason.
  std::vector<std::string> appearance_lost, geometry_lost;
  const InjectedFailures failures = InjectedFailures::from_environment();
  size_t max_building_faces = 0;  // resolved: never 0

  Job(const RunOptions& options, const DistrictInputs& inputs, const Selection& s)
      : o(options),
        in(inputs),
        selection(s),
        appearance_lost(inputs.input.layout.tiles.size()),
        geometry_lost(inputs.footprints.size()) {}

  fs::path out(const std::string& sub) const { return fs::path(o.out) / sub; }
  // The journal is the record of finished work; the report is written from it.
  bool record(const ordered_json& entry) {
    std::lock_guard<std::mutex> lock(mutex);
    if (journal->append(entry)) return true;
    write_failed = true;
    return false;
  }
  // Textures go into OUT/textures/ (mirroring their place under the tile set folder), so
  // the output folder can be moved; each is copied once, through a .part file.
  // A texture that is missing or broken (the tile's appearance loss, already reported) is
  // left out: the material is written without it. Errors: a copy that failed (the caller
  // does not write what uses it; a resume copies it again).
  Diagnostics adopt_textures(MeshSoup& soup) {
    Diagnostics errors;
    const fs::path root = fs::weakly_canonical(o.tiles.tiles);
    for (Material& m : soup.materials) {
      if (m.texture_path.empty()) continue;
      std::error_code ec;
      const fs::path from = fs::weakly_canonical(m.texture_path, ec);
      fs::path rel = from.lexically_relative(fs::is_directory(root) ? root : root.parent_path());
      if (rel.empty() || *rel.begin() == "..") rel = fs::path("other") / from.filename();
      const fs::path to = out("textures") / rel;
      std::lock_guard<std::mutex> lock(mutex);
      auto [it, fresh] = adopted.try_emplace(to.string(), true);
      if (fresh) {
        it->second = !ec && fs::exists(from, ec) && io::image_problem(from).empty();
        // Durable before the journal line of a building that uses it.
        const Diagnostics d = it->second ? io::copy_file_atomically(from, to) : Diagnostics{};
        if (d.has_errors()) {
          adopted.erase(it);
          errors.append(d);
          continue;
        }
      }
      if (it->second) {
        m.texture_path = to;
      } else {
        m.texture.clear();
        m.texture_options.clear();
        m.texture_path.clear();
      }
    }
    return errors;
  }

  void say(const Diagnostics& d) {
    std::lock_guard<std::mutex> lock(mutex);
    print_diagnostics(d);
    diagnostics.append(d);
  }
  // An exception a node caught: said, and the run is incomplete.
  void say_internal_error(const std::string& what) {
    Diagnostics d;
    d.error("", 0, what);
    say(d);
    std::lock_guard<std::mutex> lock(mutex);
    internal_errors = true;
  }
  bool internal_errors = false;  // guarded by mutex
};

ordered_json component_record(const fusion::ComponentResult& r, const Placement& p, size_t index,
                              const std::string& building) {
  ordered_json j = {{"index", index}, {"building", building}};
  j.update(component_fields(r, p));
  j["seconds"] = {{"fuse", r.seconds}};
  return j;
}

// Where a placement is on the globe, for the viewer's "fly there": WGS84 longitude and
// latitude (degrees) and height (metres) of its centre, and its normal in east-north-up
// there (`facing`). Left out when the frame cannot map the point (a NaN centre, say).
void add_position(ordered_json& record, const Placement& p, const tiling::FrameToGlobe& globe,
                  const LocalFrame& frame) {
  const Vec3 local{p.centre[0] - frame.origin[0], p.centre[1] - frame.origin[1],
                   p.centre[2] - frame.origin[2]};
  Result<tiling::EnuAnchor> a = tiling::enu_anchor(globe, local);
  if (!a) return;
  Vec3 facing{0, 0, 0};
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      facing[i] += a->rotation[i][j] * p.normal[j];
  }
  record["position"] = {{"lon", a->geodetic.lon},
                        {"lat", a->geodetic.lat},
                        {"height", a->geodetic.height},
                        {"facing", {facing[0], facing[1], facing[2]}}};
}

ordered_json not_tried(const Placement& p, size_t index, const std::string& building,
                       const std::string& status, const std::string& reason) {
  fusion::ComponentResult r;
  r.status = status == "failed" ? fusion::ComponentResult::Status::Failed
                                : fusion::ComponentResult::Status::Rejected;
  r.reason = reason;
  return component_record(r, p, index, building);
}

// A building that could not even be written as split: its placements failed with `why`
// (reported with the buildings not written; a resume tries it again).
BuildingDone failed_building(const Job& job, const std::string& id, int32_t f,
                             const std::vector<std::string>& tiles,
                             std::shared_ptr<TileToken> token, const std::string& why) {
  BuildingDone d;
  d.token = std::move(token);
  ordered_json comps = ordered_json::array();
  for (size_t i : job.in.placements_of[f])
    comps.push_back(not_tried(job.in.placements[i], i, id, "failed", why));
  d.components = comps.size();
  d.record = {{"id", id},
              {"file", "buildings/" + file_stem(id) + (job.o.obj ? ".obj" : ".glb")},
              {"complete", false},
              {"tiles", tiles},
              {"components", std::move(comps)},
              {"write_error", why},
              {"seconds", ordered_json::object()}};
  return d;
}

// Fusion of one building (runs in parallel with others): every placement it holds, in
// file order, fused one after another into its mesh.
BuildingDone fuse_one(const Job& job, BuildingJob in) {
  const auto start = Clock::now();
  tiling::SplitBuilding& b = in.building;
  BuildingDone done;
  done.token = in.token;
  const std::vector<size_t>& mine = job.in.placements_of[in.footprint];
  done.components = mine.size();
  ordered_json comps = ordered_json::array();
  MeshSoup out = std::move(b.mesh);
  size_t library_faces = 0;
  std::string problem;
  if (!b.complete) {
    const std::string& why = job.geometry_lost[in.footprint];
    problem = "the building is incomplete: " +
              (why.empty() ? std::string("a tile under it could not be read") : why);
  }
  // Textures lost cost the look, not the geometry: fusion goes on, the record says so.
  ordered_json missing = ordered_json::array();
  for (const std::string& t : b.tiles) {
    const std::string& why = job.appearance_lost[tile_index(job.in.input.layout, t)];
    if (!why.empty()) missing.push_back(why);
  }
  if (problem.empty() && b.faces > job.max_building_faces) {
    problem = "skipped: too large: the building has " + std::to_string(b.faces) +
              " faces, more than --max-building-faces " + std::to_string(job.max_building_faces) +
              " (raise it where memory allows); written as split";
  }
  std::optional<Mesh> mesh;
  if (problem.empty()) {
    if (!is_polygon_mesh(out)) repair_soup(out);
    Result<Mesh> built = build_mesh(out);
    if (built) {
      mesh = std::move(*built);
    } else {
      problem = "the building's mesh cannot be made a manifold: " +
                built.diagnostics.items().front().message;
    }
  }
  if (!problem.empty()) {
    for (size_t i : mine)
      comps.push_back(not_tried(job.in.placements[i], i, b.id, "failed", problem));
  } else {
    std::vector<Placement> local;
    const Vec3 o = out.frame->origin;
    for (size_t i : mine) {
      Placement p = job.in.placements[i];
      p.building = b.id;  // placements found by location, too
      for (int k = 0; k < 3; ++k)
        p.centre[k] -= o[k];
      local.push_back(std::move(p));
    }
    fusion::BuildingFuseOptions bo;
    bo.fuse = job.o.fuse;
    bo.building = b.id;
    // Each component's fusion contains its own exceptions (Fuser rolls it back); one that
    // escapes the building's fusion costs its components: `out` is still the split mesh.
    try {
      const fusion::BuildingFuseResult r = fusion::fuse_building(*mesh, local, job.in.library, bo);
      job.failures.maybe_throw("fuse", b.id);
      std::vector<char> seen(mine.size(), 0);
      ordered_json fused_comps = ordered_json::array();
      for (size_t k = 0; k < r.components.size(); ++k) {
        const size_t i = mine[r.placement[k]];
        seen[r.placement[k]] = 1;
        fused_comps.push_back(component_record(r.components[k], job.in.placements[i], i, b.id));
      }
      for (size_t k = 0; k < mine.size(); ++k) {
        if (!seen[k])
          fused_comps.push_back(
              not_tried(job.in.placements[mine[k]], mine[k], b.id, "failed", "not tried"));
      }
      MeshSoup fused = to_soup(*mesh);
      fused.frame = out.frame;
      out = std::move(fused);
      comps = std::move(fused_comps);
      library_faces = r.library_faces_fused;
    } catch (...) {
      const std::string why =
          "internal error while fusing the building: " + current_exception_message() +
          "; written as split, without it";
      for (size_t i : mine)
        comps.push_back(not_tried(job.in.placements[i], i, b.id, "failed", why));
      done.internal_error = "building " + b.id + ": " + why;
    }
  }
  fusion::group_surfaces_by_normal(out);
  std::sort(comps.begin(), comps.end(), [](const ordered_json& a, const ordered_json& c) {
    return a["index"].get<size_t>() < c["index"].get<size_t>();
  });
  done.record = {{"id", b.id},
                 {"file", "buildings/" + file_stem(b.id) + (job.o.obj ? ".obj" : ".glb")},
                 {"complete", b.complete && missing.empty()},
                 {"tiles", b.tiles},
                 {"faces_in", b.faces},
                 {"faces_out", out.face_count()},
                 {"gamma", fusion::face_count_ratio(out.face_count(), b.faces, library_faces)},
                 {"seam_vertices_welded", b.seam_vertices_welded},
                 {"components", std::move(comps)},
                 {"seconds", {{"fuse", seconds_since(start)}}}};
  if (!missing.empty()) done.record["appearance_lost"] = std::move(missing);
  done.mesh = std::move(out);
  return done;
}

// Errors always, warnings when asked.
void say(const Diagnostics& d, bool warnings) {
  for (const Diagnostic& item : d) {
    if (warnings || item.severity == Severity::Error) std::cerr << format(item) << '\n';
  }
}

// The journal: a fresh one, or (with --resume) the finished work of an earlier run of
// the same inputs. A part's says which part it is (`shard`; null for a whole run), so a
// resume cannot mix parts.
bool open_journal(Job& job, const ordered_json& inputs, const ordered_json& shard) {
  const fs::path path = job.out("journal.jsonl");
  if (job.o.resume) {
    bool other_inputs = false, other_part = false;
    Journal::for_each(path, [&](const nlohmann::json& e, uint64_t) {
      const std::string type = e.value("type", "");
      if (type == "run" && e["inputs"] != nlohmann::json(inputs)) other_inputs = true;
      if (type == "run" && e.value("shard", nlohmann::json()) != nlohmann::json(shard))
        other_part = true;
      if (type == "building") job.done_buildings.insert(e["record"]["id"].get<std::string>());
      if (type == "tile") job.done_tiles.insert(e["record"]["tile"].get<std::string>());
    });
    if (other_inputs) {
      std::cerr << path.string()
                << ": error: this journal is of a run with other inputs; resume with the "
                   "same options, or choose a new --out\n";
      return false;
    }
    if (other_part) {
      std::cerr << path.string()
                << ": error: this journal is of another part of the district (--shard or "
                   "--block-tiles differ, or one is a whole run); resume with the same "
                   "--shard and --block-tiles, or choose a new --out\n";
      return false;
    }
  } else if (fs::exists(path)) {
    std::cerr << path.string()
              << ": error: the output folder holds an earlier run; add --resume to finish it, "
                 "or choose a new --out\n";
    return false;
  }
  Result<Journal> journal = Journal::open(path, job.o.resume);
  job.say(journal.diagnostics);
  if (!journal) return false;
  job.journal.emplace(std::move(*journal));
  if (!job.o.resume || !fs::exists(path) || fs::file_size(path) == 0) {
    ordered_json run = {{"type", "run"}, {"inputs", inputs}};
    if (!shard.is_null()) run["shard"] = shard;
    if (!job.journal->append(run)) {  // nothing could be recorded: no run to speak of
      std::cerr << path.string()
                << ": error: cannot write the run journal (a full disk or a file-size limit?); "
                   "nothing was run\n";
      return false;
    }
  }
  return true;
}

}  // namespace

// Reads footprints, placements and the library, and assigns placements to footprints.
bool prepare_inputs(DistrictInputs& job, const RunOptions& o, bool warnings) {
  auto note = [&](const Diagnostics& d) {
    say(d, warnings);
    for (const Diagnostic& item : d) {
      if (item.severity == Severity::Warning) job.input_warnings.push_back(format(item));
    }
  };
  Result<TilesetInput> input = open_tileset_input(o.tiles);
  note(input.diagnostics);
  if (!input) return false;
  job.input = std::move(*input);
  note(job.input.tile_errors);  // each costs its own tile's buildings only
  const LocalFrame& frame = job.input.layout.frame;

  io::FootprintReadOptions fo;
  fo.id_field = o.id_field;
  fo.layer = o.layer;
  Result<FootprintSet> read = io::read_footprints(o.footprints, fo);
  note(read.diagnostics);
  if (!read) return false;
  if (read->footprints.empty()) {
    std::cerr << o.footprints << ": error: no usable building footprint ("
              << (read->skipped.empty() ? "the layer is empty"
                                        : "every feature was skipped: see the warnings above")
              << "); nothing to split the tiles by\n";
    return false;
  }
  Result<FootprintSet> local = tiling::footprints_in_frame(*read, frame);
  note(local.diagnostics);
  if (!local) return false;
  job.footprints = std::move(local->footprints);
  for (size_t f = 0; f < job.footprints.size(); ++f)
    job.footprint_of_id.emplace(job.footprints[f].id, static_cast<int32_t>(f));
  for (const SkippedFootprint& s : read->skipped) {
    if (!s.id.empty()) job.skipped_footprints.emplace(s.id, s.reason);
  }
  const tiling::FootprintIndex index(job.footprints);
  if (const std::string apart =
          footprints_meet_tiles(job.input.extents, job.input.unreadable, job.footprints, index,
                                frame, o.split.tolerance, o.footprints);
      !apart.empty()) {
    std::cerr << apart << "\n";
    return false;
  }

  Result<PlacementSet> placements = io::read_placements(o.placements);
  note(placements.diagnostics);
  if (!placements) return false;
  // The readable placements and placeholders for the unread ones, in file order.
  const size_t total = placements->placements.size() + placements->unread.size();
  job.placements.reserve(total);
  size_t next_read = 0, next_unread = 0;
  for (size_t i = 0; i < total; ++i) {
    const std::vector<UnreadPlacement>& unread = placements->unread;
    if (next_unread < unread.size() && unread[next_unread].feature == i) {
      const UnreadPlacement& u = unread[next_unread++];
      Placement p;
      p.id = u.id.empty() ? "features[" + std::to_string(i) + "]" : u.id;
      p.building = u.building;
      p.component = u.component;
      job.placements.push_back(std::move(p));
      job.unread_placements.emplace(i, u.reason);
    } else {
      job.placements.push_back(std::move(placements->placements[next_read++]));
    }
  }
  if (placements->crs && !(*placements->crs == frame.crs)) {
    Result<tiling::CrsTransform> t = tiling::CrsTransform::create(*placements->crs, frame.crs);
    note(t.diagnostics);
    if (!t) return false;
    for (size_t i = 0; i < job.placements.size(); ++i) {
      if (job.unread_placements.count(i)) continue;
      Placement& p = job.placements[i];
      Result<Vec3> c = t->apply(p.centre);
      if (!c) {
        note(c.diagnostics);
        return false;
      }
      p.centre = *c;
    }
  }
  if (o.library.empty()) {
    job.library = synth::default_component_library();
  } else {
    Result<std::vector<Component>> library = io::read_component_library(o.library);
    note(library.diagnostics);
    if (!library) return false;
    job.library = std::move(*library);
  }

  job.placements_of.resize(job.footprints.size());
  for (size_t i = 0; i < job.placements.size(); ++i) {
    if (job.unread_placements.count(i)) continue;  // reported with the unassigned ones
    const Placement& p = job.placements[i];
    int32_t f = kNone;
    if (!p.building.empty()) {
      auto it = job.footprint_of_id.find(p.building);
      if (it != job.footprint_of_id.end()) f = it->second;
    } else {
      f = index.owner({p.centre[0] - frame.origin[0], p.centre[1] - frame.origin[1]},
                      o.placement_tolerance);
    }
    if (f == kNone)
      job.unassigned.push_back(i);
    else
      job.placements_of[f].push_back(i);
  }
  std::vector<Vec3> centres;
  for (size_t i = 0; i < job.placements.size(); ++i) {
    if (!job.unread_placements.count(i)) centres.push_back(job.placements[i].centre);
  }
  if (const std::string apart = placements_meet_footprints(
          centres, centres.size() - job.unassigned.size(), job.footprints, frame, o.placements);
      !apart.empty()) {
    std::cerr << apart << "\n";
    return false;
  }
  return true;
}

ordered_json inputs_json(const RunOptions& o) {
  std::string formats;
  for (const auto& [on, name] : {std::pair{o.obj, "obj"}, {o.glb, "glb"}, {o.tiles3d, "3dtiles"}}) {
    if (!on) continue;
    if (!formats.empty()) formats += ',';
    formats += name;
  }
  return {{"tiles", o.tiles.tiles},
          {"formats", formats},
          {"srs", o.tiles.srs},
          {"origin", o.tiles.origin},
          {"lod", o.tiles.lod},
          {"footprints", o.footprints},
          {"id_field", o.id_field},
          {"layer", o.layer},
          {"placements", o.placements},
          {"library", o.library.empty() ? "(shipped)" : o.library},
          {"tolerance", o.split.tolerance},
          {"weld_tolerance", o.split.weld_tolerance},
          {"frames", fusion::frames_name(o.fuse.frames)},
          {"component_texture", fusion::texture_name(o.fuse.texture)}};
}

bool write_tileset_from_journal(const fs::path& out) {
  std::vector<tiling::TileContent> contents;
  Journal::for_each(out / "journal.jsonl", [&](const nlohmann::json& e, uint64_t) {
    if (e.contains("record") && e["record"].contains("glb"))
      contents.push_back(tile_content(e["record"]["glb"]));
  });
  Result<TilesetNode> tree = tiling::build_tile_tree(contents);
  print_diagnostics(tree.diagnostics);
  const Diagnostics w = tree ? io::write_tileset_json(out / "tileset.json", *tree) : Diagnostics{};
  print_diagnostics(w);
  return tree && !w.has_errors();
}

void print_summary(const std::string& what, bool complete, const run_report::Totals& totals,
                   size_t unreadable_tiles, const fs::path& out) {
  std::cout << what << (complete ? " complete: " : " INCOMPLETE: ") << totals.fused << " of "
            << totals.placements << " placements fused (" << totals.rejected << " rejected, "
            << totals.failed << " failed) on " << totals.buildings << " buildings; "
            << unreadable_tiles << " tiles not read whole; ";
  if (totals.unwritten_buildings + totals.unwritten_tiles > 0) {
    std::cout << totals.unwritten_buildings << " buildings and " << totals.unwritten_tiles
              << " tiles not written (see the errors above; --resume writes them); ";
  }
  if (totals.written)
    std::cout << "report in " << (out / "report.json").string() << "\n";
  else
    std::cout << "report.json and components.csv could not be written\n";
}

int run_district_job(const RunOptions& o) {
  if (o.mpi) {
#ifdef SEMANTICMESH_HAVE_MPI
    return run_mpi_job(o);
#else
    std::cerr << "error: --mpi: this build of semanticmesh has no MPI (configure with Open MPI "
                 "installed, -DSEMANTICMESH_MPI=ON); use --shard K/N and merge instead\n";
    return kExitUsageError;
#endif
  }
  const auto start = Clock::now();
  if (const Diagnostics made = io::create_folders(fs::path(o.out)); made.has_errors()) {
    print_diagnostics(made);
    return kExitInputError;
  }
  std::string locked;
  const std::optional<OutLock> lock = OutLock::take(fs::path(o.out), locked);
  if (!lock) {
    std::cerr << locked << "\n";
    return kExitInputError;
  }
  DistrictInputs in;
  if (!prepare_inputs(in, o)) return kExitInputError;
  if (!o.shard) return run_part(in, o, nullptr, start);
  const BlockPartition partition = make_partition(in, o);
  const Part part = make_part(partition, *o.shard);
  return run_part(in, o, &part, start);
}

// Physical memory / threads / 4 kB: fusion holds about 1 kB a face (the CGAL mesh, its
// search trees and the soups; measured: the dense Sceaux test, 175k faces, peaks at
// 188 MB in all), with room for the tiles in flight.
size_t default_max_building_faces(int threads) {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 2'000'000;
  const double bytes = static_cast<double>(pages) * static_cast<double>(page);
  return static_cast<size_t>(bytes / std::max(threads, 1) / 4096.0);
}

int run_part(const DistrictInputs& in, const RunOptions& o, const Part* part,
             Clock::time_point start) {
  const Selection everything =
      part ? Selection{} : select_all(in.input.layout.tiles.size(), in.footprints.size());
  const Selection& selection = part ? part->selection : everything;
  Job job(o, in, selection);
  const int threads = o.threads > 0 ? o.threads : oneapi::tbb::info::default_concurrency();
  job.max_building_faces =
      o.max_building_faces > 0 ? o.max_building_faces : default_max_building_faces(threads);
  std::error_code ec;
  Diagnostics folders = io::create_folders(job.out("buildings"));
  if (!folders.has_errors()) folders = io::create_folders(job.out("remainder"));
  if (folders.has_errors()) {
    print_diagnostics(folders);
    return kExitInputError;
  }
  const ordered_json inputs = inputs_json(o);
  const ordered_json shard = part ? ordered_json{{"index", part->shard.index},
                                                 {"count", part->shard.count},
                                                 {"block_tiles", part->partition->block_tiles}}
                                  : ordered_json();
  if (!open_journal(job, inputs, shard)) return kExitInputError;
  // A part's manifest says it finished: gone until this run has.
  if (part) fs::remove(job.out(kShardManifest), ec);
  // The outputs' CRS and the tile set's origin, as ContextCapture states them; each OBJ
  // also says its own frame (# SRS / # SRSOrigin: its building's origin).
  const Diagnostics meta =
      io::write_tileset_metadata(job.out("metadata.xml"), in.input.layout.frame);
  job.say(meta);
  if (meta.has_errors()) return kExitInputError;

  const io::TileSetLayout& layout = in.input.layout;
  tiling::Splitter splitter(layout.frame, in.footprints, in.input.extents, o.split);
  const std::vector<size_t> order = splitter.visit_order();
  // A tile is needed while its remainder or a building on it is not done. A part skips
  // the tiles it does not read: every building it owns has all its tiles read, in the
  // same order as in a whole run, so it is assembled from the same pieces.
  std::vector<char> needed(layout.tiles.size(), 0);
  size_t tiles_total = 0;
  for (size_t k = 0; k < layout.tiles.size(); ++k) {
    if (!selection.read_tile[k]) continue;
    ++tiles_total;
    needed[k] = selection.own_tile[k] && !job.done_tiles.count(layout.tiles[k].name);
    for (int32_t f : splitter.footprints_of_tile(k)) {
      needed[k] = needed[k] ||
                  (selection.own_footprint[f] && !job.done_buildings.count(in.footprints[f].id));
    }
  }
  size_t buildings_total = 0,
         placements_total =
             selection.own_unassigned ? in.unassigned.size() + in.unread_placements.size() : 0;
  for (size_t f = 0; f < in.footprints.size(); ++f) {
    if (!selection.own_footprint[f]) continue;
    buildings_total += !job.done_buildings.count(in.footprints[f].id);
    placements_total += in.placements_of[f].size();
  }

  // Tiles in flight (read, split, or with buildings not yet written): the memory bound.
  const size_t in_flight = 2 * static_cast<size_t>(threads) + 2;
  std::optional<Progress> progress;
  if (!o.quiet) progress.emplace("run", tiles_total, buildings_total, placements_total);
  double load_seconds = 0, split_seconds = 0, write_seconds = 0;

  // PROJ transformations keep state: one per serial node that writes GLBs.
  std::optional<tiling::FrameToGlobe> globe_for_remainders;
  oneapi::tbb::enumerable_thread_specific<std::optional<tiling::FrameToGlobe>> globes;
  if (o.glb) {
    Result<tiling::FrameToGlobe> g = tiling::FrameToGlobe::create(layout.frame);
    job.say(g.diagnostics);
    if (!g) return kExitInputError;
    globe_for_remainders.emplace(std::move(*g));
  }

  oneapi::tbb::task_arena arena(threads);
  arena.execute([&] {
    flow::graph g;
    size_t next = 0;
    flow::input_node<TileMsg> source(g, [&](oneapi::tbb::flow_control& fc) -> TileMsg {
      if (next == order.size()) {
        fc.stop();
        return {};
      }
      const size_t k = order[next];
      TileMsg m{next++, k, !needed[k]};
      return m;
    });
    flow::limiter_node<TileMsg> limiter(g, in_flight);
    auto load_tile = [&](LoadedTile& t) {
      if (in.input.single_mesh) {
        t.mesh = *in.input.single_mesh;
      } else if (!in.input.unreadable[t.tile].empty()) {  // said when the inputs were read
        t.lost = Lost::Geometry;
        t.reason = in.input.unreadable[t.tile];
      } else {
        job.failures.maybe_throw("load", layout.tiles[t.tile].name);
        Result<MeshSoup> r = read_tile(layout.tiles[t.tile]);
        t.diagnostics = std::move(r.diagnostics);
        t.mesh = std::move(r.value);
        note_loss(t);
      }
    };
    flow::function_node<TileMsg, LoadedTile> load(g, flow::unlimited, [&](const TileMsg& m) {
      LoadedTile t;
      t.seq = m.seq;
      t.tile = m.tile;
      t.skip = m.skip;
      if (m.skip) return t;
      const auto t0 = Clock::now();
      try {
        load_tile(t);
      } catch (...) {  // costs this tile only, as an unreadable one
        t.mesh.reset();
        t.diagnostics.error(layout.tiles[m.tile].name, 0,
                            "internal error while reading it: " + current_exception_message());
        t.lost = Lost::Geometry;
        t.reason = format(t.diagnostics.items().back());
      }
      t.seconds = seconds_since(t0);
      return t;
    });

    flow::sequencer_node<LoadedTile> in_order(g, [](const LoadedTile& t) { return t.seq; });
    // A building's files are written where it was fused (in parallel: different files);
    // the journal line, the progress and the limiter's token then go through one node.
    auto write_files = [&](BuildingDone& d) {
      const auto t0 = Clock::now();
      job.failures.maybe_throw("write", d.record["id"].get<std::string>());
      io::ObjWriteOptions wo;
      wo.comment = "building " + d.record["id"].get<std::string>() + " by semanticmesh run";
      const std::string id = d.record["id"].get<std::string>();
      Diagnostics w = job.adopt_textures(d.mesh);
      if (o.obj && !w.has_errors())
        w = io::write_obj(d.mesh, job.out(d.record["file"].get<std::string>()), wo);
      if (o.glb && !w.has_errors()) {
        std::map<std::string, std::string> component_of_group;
        for (const auto& c : d.record["components"]) {
          if (c["status"] == "fused")
            component_of_group[c["group"].get<std::string>()] = c["component"].get<std::string>();
        }
        std::optional<tiling::FrameToGlobe>& globe = globes.local();  // PROJ: one per thread
        if (!globe) {
          Result<tiling::FrameToGlobe> made = tiling::FrameToGlobe::create(layout.frame);
          w.append(made.diagnostics);
          if (made) globe.emplace(std::move(*made));
        }
        if (globe) {
          for (auto& c : d.record["components"])
            add_position(c, job.in.placements[c["index"].get<size_t>()], *globe, layout.frame);
          Result<ordered_json> glb = write_glb_content(
              *globe, layout.frame, d.mesh, {0, 0, bounds(d.mesh).min[2]}, job.out(""),
              "buildings/" + file_stem(id) + ".glb", id, component_of_group);
          w.append(glb.diagnostics);
          if (glb) d.record["glb"] = std::move(*glb);
        }
      }
      job.say(w);
      d.record["seconds"]["write"] = seconds_since(t0);
      d.mesh = MeshSoup();  // written: nothing more to hold
      if (!w.has_errors()) return true;
      // Not half a building: what of it was written goes (a resume writes it whole).
      remove_outputs(job.out("buildings/" + file_stem(id)));
      for (const Diagnostic& e : w) {
        if (e.severity == Severity::Error) {
          d.record["write_error"] = format(e);
          break;
        }
      }
      return false;
    };
    // write_files with its exceptions: nothing half written stays, the error is the record's.
    auto write_contained = [&](BuildingDone& d) {
      try {
        return write_files(d);
      } catch (...) {
        const std::string id = d.record["id"].get<std::string>();
        remove_outputs(job.out("buildings/" + file_stem(id)));
        d.record["write_error"] = "internal error while writing it: " + current_exception_message();
        job.say_internal_error("building " + id + ": " +
                               d.record["write_error"].get<std::string>());
        d.mesh = MeshSoup();
        return false;
      }
    };
    flow::function_node<BuildingDone, flow::continue_msg> write(
        g, flow::serial, [&](BuildingDone d) {
          try {
            write_seconds += d.record["seconds"].value("write", 0.0);
            if (d.written && !job.record({{"type", "building"}, {"record", d.record}})) {
              d.written = false;  // its files are there, but nothing says so: a resume redoes it
              d.record["write_error"] = job.out("journal.jsonl").string() +
                                        ": error: the journal line could not be written";
            }
            if (!d.written) {
              std::lock_guard<std::mutex> lock(job.mutex);
              job.write_failed = true;
              job.unwritten.emplace(d.record["id"].get<std::string>(), d.record);
            }
            if (progress) progress->building_done(d.components);
          } catch (...) {  // the journal line is not there: a resume does it again
            job.say_internal_error("recording building " + d.record.value("id", std::string()));
          }
          // Always: the tile's token holds the limiter.
          if (--d.token->pending == 0) limiter.decrementer().try_put(flow::continue_msg());
          return flow::continue_msg();
        });
    flow::function_node<BuildingJob, BuildingDone> fuse(g, flow::unlimited, [&](BuildingJob b) {
      const std::string id = b.building.id;
      const int32_t f = b.footprint;
      const std::shared_ptr<TileToken> token = b.token;
      const std::vector<std::string> tiles = b.building.tiles;
      try {
        BuildingDone d = fuse_one(job, std::move(b));
        if (!d.internal_error.empty()) job.say_internal_error(d.internal_error);
        d.written = write_contained(d);
        return d;
      } catch (...) {  // even the split mesh could not be written: listed as failed
        return failed_building(job, id, f, tiles, token,
                               "internal error: " + current_exception_message());
      }
    });
    // A tile's loss costs the buildings on it only: noted before any of them is released.
    auto note_tile_loss = [&](const LoadedTile& t) {
      const std::string& name = layout.tiles[t.tile].name;
      std::lock_guard<std::mutex> lock(job.mutex);
      if (t.lost == Lost::Appearance) {
        job.appearance_lost[t.tile] = name + ": " + t.reason;
      } else {
        job.failed_reads.push_back(t.tile);
        for (int32_t f : splitter.footprints_of_tile(t.tile)) {
          if (job.geometry_lost[f].empty())
            job.geometry_lost[f] =
                "tile " + name + " could not be read" + (t.mesh ? " whole: " : ": ") + t.reason;
        }
        if (t.mesh) splitter.mark_incomplete(t.tile);
      }
      if (selection.own_tile[t.tile]) {
        job.tile_problems.push_back({{"tile", name}, {"lost", loss_name(t)}, {"reason", t.reason}});
      }
    };
    // Splits a read tile and writes its remainder; the buildings it completes come back.
    auto split_tile = [&](LoadedTile& t, Clock::time_point t0) {
      const std::string& name = layout.tiles[t.tile].name;
      job.failures.maybe_throw("split", name);
      job.say(t.diagnostics);
      tiling::TileOutput out = splitter.add_tile(t.tile, *t.mesh);
      t.mesh.reset();
      if (selection.own_tile[t.tile] && !job.done_tiles.count(name)) {
        out.remainder.frame = layout.frame;
        Diagnostics w = job.adopt_textures(out.remainder);
        if (o.obj && !w.has_errors())
          w = io::write_obj(out.remainder, job.out("remainder/" + file_stem(name) + ".obj"));
        ordered_json rec = run_report::account_json(out.account);
        if (o.glb && out.remainder.face_count() > 0 && !w.has_errors()) {
          const Bounds box = bounds(out.remainder);
          const Vec3 anchor{(box.min[0] + box.max[0]) / 2, (box.min[1] + box.max[1]) / 2,
                            box.min[2]};
          Result<ordered_json> glb =
              write_glb_content(*globe_for_remainders, layout.frame, out.remainder, anchor,
                                job.out(""), "remainder/" + file_stem(name) + ".glb", name, {});
          w.append(glb.diagnostics);
          if (glb) rec["glb"] = std::move(*glb);
        }
        job.say(w);
        rec["seconds"] = {{"load", t.seconds}, {"split", seconds_since(t0)}};
        // Not recorded (not written, or the journal line failed): a resume writes it again.
        if (w.has_errors() || !job.record({{"type", "tile"}, {"record", rec}})) {
          if (w.has_errors()) remove_outputs(job.out("remainder/" + file_stem(name)));
          std::lock_guard<std::mutex> lock(job.mutex);
          job.write_failed = true;
          job.unwritten_tiles.push_back(name);
        }
      }
      return std::move(out.released);
    };
    flow::function_node<LoadedTile, flow::continue_msg> split(g, flow::serial, [&](LoadedTile t) {
      const auto t0 = Clock::now();
      const std::string& name = layout.tiles[t.tile].name;
      std::vector<tiling::SplitBuilding> released;
      if (!t.skip && t.lost != Lost::Nothing) note_tile_loss(t);
      if (!t.mesh) {
        if (!t.skip) job.say(t.diagnostics);
        released = splitter.skip_tile(t.tile);
      } else {
        try {
          released = split_tile(t, t0);
        } catch (...) {  // the tile's buildings are incomplete, as for an unreadable one
          const std::string why =
              "internal error while splitting it: " + current_exception_message();
          job.say_internal_error("tile " + name + ": " + why);
          remove_outputs(job.out("remainder/" + file_stem(name)));
          if (t.lost != Lost::Nothing && selection.own_tile[t.tile]) {  // listed once
            std::lock_guard<std::mutex> lock(job.mutex);
            job.tile_problems.pop_back();
          }
          t.mesh.reset();
          t.lost = Lost::Geometry;
          t.reason = name + ": error: " + why;
          note_tile_loss(t);
          try {
            released = splitter.skip_tile(t.tile);
          } catch (...) {
            job.say_internal_error("tile " + name + ": " + current_exception_message());
          }
        }
      }
      load_seconds += t.seconds;
      split_seconds += seconds_since(t0);
      auto token = std::make_shared<TileToken>();
      std::vector<BuildingJob> jobs;
      for (tiling::SplitBuilding& b : released) {
        const int32_t f = in.footprint_of_id.at(b.id);
        // Another part's building (its pieces here are not all of it), or one done.
        if (!selection.own_footprint[f] || job.done_buildings.count(b.id)) continue;
        jobs.push_back({std::move(b), f, token});
      }
      token->pending = jobs.size() + 1;  // +1: this node's own hold until all are sent
      for (BuildingJob& j : jobs)
        fuse.try_put(std::move(j));
      if (progress && selection.read_tile[t.tile]) progress->tile_done();
      if (--token->pending == 0) limiter.decrementer().try_put(flow::continue_msg());
      return flow::continue_msg();
    });
    flow::make_edge(source, limiter);
    flow::make_edge(limiter, load);
    flow::make_edge(load, in_order);
    flow::make_edge(in_order, split);
    flow::make_edge(fuse, write);
    source.activate();
    try {
      g.wait_for_all();
    } catch (...) {  // every node contains its own; this is the last line of defence
      job.say_internal_error("the flow graph stopped: " + current_exception_message());
    }
  });
  progress.reset();

  // Buildings no tile gave a face, and placements on no footprint: reported, not lost
  // (each by the part that owns it).
  std::vector<ordered_json> others;
  std::map<int32_t, std::string> lost;  // footprint -> an unreadable tile under it
  std::sort(job.failed_reads.begin(), job.failed_reads.end());
  for (size_t k : job.failed_reads) {
    for (int32_t f : splitter.footprints_of_tile(k))
      lost.emplace(f, layout.tiles[k].name);
  }
  std::vector<std::string> lost_buildings;
  ordered_json lost_footprints = ordered_json::array();  // for merge: id and footprint index
  for (const std::string& id : splitter.empty_footprints()) {
    const int32_t f = in.footprint_of_id.at(id);
    if (!selection.own_footprint[f]) continue;   // another part's
    if (job.done_buildings.count(id)) continue;  // written by the run this one resumes
    const auto it = lost.find(f);
    if (it != lost.end()) {
      lost_buildings.push_back(id);
      lost_footprints.push_back({{"id", id}, {"footprint", f}});
    }
    for (size_t i : in.placements_of[f]) {
      others.push_back(it != lost.end() ? not_tried(in.placements[i], i, id, "failed",
                                                    "building " + id + " lies on tile " +
                                                        it->second + ", which could not be read")
                                        : not_tried(in.placements[i], i, id, "rejected",
                                                    "the tile set has no faces of building " + id));
    }
  }
  if (selection.own_unassigned) {
    for (size_t i : in.unassigned) {
      const Placement& p = in.placements[i];
      std::string why = "on no footprint";
      if (!p.building.empty()) {
        const auto skipped = in.skipped_footprints.find(p.building);
        why = skipped == in.skipped_footprints.end()
                  ? "no footprint has the id " + p.building
                  : "footprint " + p.building + " was left out of " + o.footprints + ": " +
                        skipped->second;
      }
      others.push_back(not_tried(p, i, p.building, "rejected", why));
    }
    for (const auto& [i, why] : in.unread_placements) {
      const Placement& p = in.placements[i];
      others.push_back(
          not_tried(p, i, p.building, "rejected", "unreadable in " + o.placements + ": " + why));
    }
  }
  // Buildings fused but not written (a full disk, say): their placements failed.
  for (const auto& [id, record] : job.unwritten) {
    for (const auto& c : record["components"]) {
      const size_t i = c["index"].get<size_t>();
      others.push_back(not_tried(
          in.placements[i], i, id, "failed",
          "building " + id + " was not written: " + record["write_error"].get<std::string>()));
    }
  }
  if (globe_for_remainders) {
    for (ordered_json& c : others)
      add_position(c, in.placements[c["index"].get<size_t>()], *globe_for_remainders, layout.frame);
  }
  // tileset.json over every GLB the journal knows (this run's and the ones it resumed).
  const bool tileset_failed = o.tiles3d && !write_tileset_from_journal(fs::path(o.out));

  run_report::Summary summary;
  summary.inputs = inputs;
  summary.journal = job.out("journal.jsonl");
  if (part)
    summary.others = others;  // and to its manifest, below
  else
    summary.others = std::move(others);
  summary.tile_problems = job.tile_problems;
  summary.lost_buildings = lost_buildings;
  for (const auto& [id, record] : job.unwritten)
    summary.unwritten_buildings.push_back(id);
  summary.unwritten_tiles = job.unwritten_tiles;
  std::sort(summary.unwritten_tiles.begin(), summary.unwritten_tiles.end());
  summary.input_warnings = in.input_warnings;
  summary.tiles_total = selection.own_tiles;
  summary.threads = threads;
  summary.seconds = {{"wall", seconds_since(start)},
                     {"load", load_seconds},
                     {"split", split_seconds},
                     {"write", write_seconds}};
  const run_report::Totals totals = run_report::write(fs::path(o.out), summary);
  const bool complete = job.tile_problems.empty() && !job.write_failed && totals.written &&
                        !job.internal_errors && !tileset_failed &&
                        totals.incomplete_buildings == 0 && lost_buildings.empty();
  if (part) {
    // The manifest last: what merge needs of this part, and the sign that it finished.
    PartEnd end{complete,
                job.tile_problems,
                std::move(lost_footprints),
                std::move(others),
                summary.unwritten_buildings,
                summary.unwritten_tiles,
                threads,
                summary.seconds};
    if (!write_shard_manifest(fs::path(o.out), *part, in, order, inputs, end))
      return kExitInputError;
  }
  if (!o.quiet) {
    std::string what = part ? "shard " : "run";
    if (part) what += to_string(part->shard);
    print_summary(what, complete, totals, job.tile_problems.size(), fs::path(o.out));
  }
  return complete ? kExitOk : kExitInputError;
}

}  // namespace semanticmesh::pipeline
