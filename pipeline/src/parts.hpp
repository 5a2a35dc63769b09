#pragma once
// Parts of a district run (internal to pipeline). A part - a shard (`run --shard K/N`),
// or one block of an MPI run (shard b/B) - is the flow graph over some blocks of the
// district (blocks.hpp) writing a normal run folder, plus shard.json, written last, so its
// presence means the part finished: the shard, the blocks, the inputs, the tiles and
// buildings it owns, and the end-of-run records merge needs (placements no building took,
// its unreadable tiles, lost buildings). Merging links (or copies) the parts' files into
// one folder and writes the journal, report.json, components.csv, tileset.json and
// metadata.xml a one-process run would have written.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "run_job.hpp"
#include "semanticmesh/pipeline/blocks.hpp"

namespace semanticmesh::pipeline {

inline constexpr const char* kShardManifest = "shard.json";
// 2: tile_problems in place of failed_tiles; 3: internal_errors.
inline constexpr int kShardFormat = 3;

// A part's folder and its manifest, as merge reads it.
struct Shard {
  std::filesystem::path dir;
  nlohmann::ordered_json manifest;
  size_t index = 0;
};

// The manifest of the part in `dir`, or nothing with what is wrong in `problems`: no such
// folder, not finished (no shard.json), not a manifest of this version.
std::optional<Shard> read_shard_manifest(const std::filesystem::path& dir,
                                         std::vector<std::string>& problems);

// The district's blocks of o.block_tiles tiles, from the Splitter's visit order.
BlockPartition make_partition(const DistrictInputs& in, const RunOptions& o);

// One run's share of the district: shard K of N, its blocks [first, end), what it reads
// and owns.
struct Part {
  ShardSpec shard;
  const BlockPartition* partition = nullptr;
  size_t first = 0, end = 0;
  Selection selection;
};
Part make_part(const BlockPartition& partition, const ShardSpec& shard);

// What a part found at its end (for the whole district, merge puts these together).
struct PartEnd {
  bool complete = false;
  std::vector<nlohmann::ordered_json> tile_problems;  // its own, in visit order
  nlohmann::ordered_json lost_buildings;              // [{"id", "footprint": index}]
  std::vector<nlohmann::ordered_json> others;         // placements no building took
  std::vector<std::string> unwritten_buildings, unwritten_tiles;
  bool internal_errors = false;  // an exception a node caught: the merged run is incomplete
  int threads = 0;
  nlohmann::ordered_json seconds;
};

// OUT/shard.json, through a .part file, durable. False (said to `events`) when it cannot
// be written.
bool write_shard_manifest(const std::filesystem::path& out, const Part& part,
                          const DistrictInputs& in, const std::vector<size_t>& visit_order,
                          const nlohmann::ordered_json& inputs, const PartEnd& end,
                          const JobEvents& events);

// Merges the folders of shards 0/N .. N-1/N (in any order) into `out`; `what` names it in
// the summary ("merge", "mpi run"); `take_lock`: OUT's lock (false when the caller holds
// it: rank 0 of an MPI run). BadRequest when the shards are not one complete set
// (missing, twice, unfinished, of another run: each named).
JobSummary merge_parts(const std::vector<std::filesystem::path>& parts,
                       const std::filesystem::path& out, const JobEvents& events,
                       Clock::time_point start, const std::string& what = "merge",
                       bool take_lock = true);

}  // namespace semanticmesh::pipeline
