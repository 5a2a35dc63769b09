#pragma once
// report.json and components.csv of a district run (internal to pipeline), written from
// the run's journal - the record of every finished building and tile, this run's and the
// runs it resumed - one building at a time, so memory does not grow with the district.
// Every placement appears exactly once. Timings sit under keys named "seconds" and in the
// CSV's last column, so the rest can be compared between runs byte for byte.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semanticmesh/pipeline/job_events.hpp"
#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::pipeline::run_report {

nlohmann::ordered_json account_json(const tiling::TileAccount& t);

struct Summary {
  nlohmann::ordered_json inputs;
  std::filesystem::path journal;
  std::vector<nlohmann::ordered_json> others;  // placements no building took
  // Tiles not read, or not all of them (report.json's failed_tiles: their names): {"tile", "lost":
  // "everything" | "geometry" | "appearance", "reason"}.
  std::vector<nlohmann::ordered_json> tile_problems;
  std::vector<std::string> lost_buildings;  // only on unreadable tiles: nothing of them read
  std::vector<std::string> unwritten_buildings, unwritten_tiles;  // sorted
  std::vector<std::string> input_warnings;  // what the readers skipped or repaired, as said
  size_t tiles_total = 0;
  int threads = 0;
  nlohmann::ordered_json seconds;  // per stage and wall
};

struct Totals {
  size_t placements = 0, fused = 0, rejected = 0, failed = 0;
  size_t buildings = 0, incomplete_buildings = 0, unwritten_buildings = 0, unwritten_tiles = 0;
  bool written = false;  // both files are in place
};

// Writes OUT/report.json (buildings sorted by id, one per line; tiles by name) and
// OUT/components.csv (by building, then input order; placements no building took last),
// each to a .part file renamed when complete; a file that cannot be written is said to
// `events`.
Totals write(const std::filesystem::path& out, const Summary& summary, const JobEvents& events);

}  // namespace semanticmesh::pipeline::run_report
