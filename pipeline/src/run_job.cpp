// The district job's entry (district_job.hpp): the output folder taken, the inputs read
// once, then the flow graph over the whole district or this run's shard (part_run.cpp);
// `--mpi` goes to mpi_driver.cpp.

#include "run_job.hpp"

#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "journal.hpp"
#include "levels.hpp"
#include "out_lock.hpp"
#include "parts.hpp"
#include "semanticmesh/io/durable_file.hpp"
#include "semanticmesh/io/tileset_json.hpp"
#include "semanticmesh/pipeline/glb_output.hpp"

namespace semanticmesh::pipeline {

namespace fs = std::filesystem;

bool write_tileset_from_journal(const fs::path& out, const JobEvents& events) {
  std::vector<tiling::TileContent> contents;
  std::optional<nlohmann::json> plan_line;
  std::map<std::string, tiling::TileContent> levels;  // by tile name; a resume's last
  Journal::for_each(out / "journal.jsonl", [&](const nlohmann::json& e, uint64_t) {
    const std::string type = e.value("type", "");
    if (type == "levels" && !plan_line) plan_line = e["plan"];
    if (!e.contains("record") || !e["record"].contains("glb") || e["record"]["glb"].is_null())
      return;
    tiling::TileContent c = tile_content(e["record"]["glb"]);
    if (type == "level") {
      c.geometric_error = e["record"]["glb"].value("geometric_error", 0.0);
      levels[e["record"]["tile"].get<std::string>()] = std::move(c);
    } else {
      contents.push_back(std::move(c));
    }
  });
  Result<TilesetNode> tree;
  if (plan_line) {  // levels of detail: the tree as planned, the levels as made
    Result<LevelPlan> plan = plan_from_record(*plan_line);
    events.say(plan.diagnostics);
    if (!plan) return false;
    std::map<std::string, tiling::TileContent> leaves;
    for (tiling::TileContent& c : contents)
      leaves.emplace(c.uri, std::move(c));
    std::vector<std::optional<tiling::TileContent>> made(plan->plan.nodes.size());
    for (size_t n = 0; n < made.size(); ++n) {
      const auto it = levels.find(plan->plan.nodes[n].name);
      if (it != levels.end()) made[n] = it->second;
    }
    tree = tiling::build_tile_tree(plan->plan, leaves, made);
  } else {
    tree = tiling::build_tile_tree(contents);
  }
  events.say(tree.diagnostics);
  if (!tree) return false;
  io::TilesetJsonOptions jo;
  jo.geometric_error = tiling::tileset_geometric_error(*tree);
  const Diagnostics w = io::write_tileset_json(out / "tileset.json", *tree, jo);
  events.say(w);
  return !w.has_errors();
}

JobSummary ran(const std::string& what, bool complete, const run_report::Totals& totals,
               size_t tiles_not_read_whole, const fs::path& out) {
  JobSummary s;
  s.status = complete ? JobStatus::Complete : JobStatus::Incomplete;
  s.what = what;
  s.placements = totals.placements;
  s.fused = totals.fused;
  s.rejected = totals.rejected;
  s.failed = totals.failed;
  s.buildings = totals.buildings;
  s.tiles_not_read_whole = tiles_not_read_whole;
  s.unwritten_buildings = totals.unwritten_buildings;
  s.unwritten_tiles = totals.unwritten_tiles;
  s.report_written = totals.written;
  s.report = out / "report.json";
  return s;
}

JobEvents keeping_errors(const JobEvents& events, Diagnostics& errors) {
  JobEvents kept = events;
  auto mutex = std::make_shared<std::mutex>();
  kept.on_diagnostic = [said = events.on_diagnostic, &errors, mutex](const Diagnostic& d) {
    if (d.severity == Severity::Error) {
      std::lock_guard<std::mutex> lock(*mutex);
      errors.add(d);
    }
    if (said) said(d);
  };
  return kept;
}

namespace {
JobSummary run_job(const RunOptions& o);
}  // namespace

JobSummary run_district_job(const RunOptions& options) {
  Diagnostics errors;
  RunOptions o = options;
  o.events = keeping_errors(options.events, errors);
  JobSummary s = run_job(o);
  s.errors = std::move(errors);
  return s;
}

namespace {

JobSummary run_job(const RunOptions& o) {
  if (o.mpi) {
#ifdef SEMANTICMESH_HAVE_MPI
    return run_mpi_job(o);
#else
    o.events.error("",
                   "--mpi: this build of semanticmesh has no MPI (configure with Open MPI "
                   "installed, -DSEMANTICMESH_MPI=ON); use --shard K/N and merge instead");
    return stopped(JobStatus::BadRequest);
#endif
  }
  const auto start = Clock::now();
  Diagnostics refused;
  const std::optional<OutLock> lock = OutLock::take(fs::path(o.out), refused);
  if (!lock) {
    o.events.say(refused);
    return stopped(JobStatus::NotRun);
  }
  DistrictInputs in;
  if (!prepare_inputs(in, o)) return stopped(JobStatus::NotRun);
  if (!o.shard) return run_part(in, o, nullptr, start);
  const BlockPartition partition = make_partition(in, o);
  const Part part = make_part(partition, *o.shard);
  return run_part(in, o, &part, start);
}

}  // namespace

}  // namespace semanticmesh::pipeline
