#pragma once
// report.json and components.csv of a district run (internal to pipeline): every
// placement exactly once, with its status and reason, per building and per tile records,
// totals. Timings sit under keys named "seconds", so the rest of the report can be
// compared between runs byte for byte.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::pipeline::run_report {

nlohmann::ordered_json account_json(const tiling::TileAccount& t);

struct Summary {
  nlohmann::ordered_json inputs;
  std::vector<nlohmann::ordered_json> buildings;  // records with their "components"
  std::vector<nlohmann::ordered_json> tiles;      // account records
  std::vector<nlohmann::ordered_json> others;     // placements no building took
  std::vector<nlohmann::ordered_json> failed_tiles;
  std::vector<std::string> lost_buildings;  // only on unreadable tiles: nothing of them read
  size_t tiles_total = 0;
  int threads = 0;
  nlohmann::ordered_json seconds;  // per stage and wall
};

struct Totals {
  size_t placements = 0, fused = 0, rejected = 0, failed = 0;
  size_t buildings = 0, incomplete_buildings = 0;
  bool written = false;  // both files are in place
};

// Sorts the records (buildings and tiles by name, placements by their order in the
// input) and writes OUT/report.json and OUT/components.csv, each all or nothing.
Totals write(const std::filesystem::path& out, Summary summary);

}  // namespace semanticmesh::pipeline::run_report
