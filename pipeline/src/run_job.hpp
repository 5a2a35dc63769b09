#pragma once
// The district job's pieces, shared by its drivers (internal to pipeline): the inputs, read
// once per process; one run of the flow graph over the whole district or a part of it
// (a shard, or one block of an MPI run) into one folder; what every run and merge writes
// at the end.

#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "run_report.hpp"
#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/pipeline/district_job.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {

using Clock = std::chrono::steady_clock;

struct DistrictInputs {
  TilesetInput input;
  std::vector<Footprint> footprints;               // in the tile set's frame
  std::vector<Placement> placements;               // centres in the tile set's CRS
  std::vector<std::vector<size_t>> placements_of;  // per footprint, in file order
  std::vector<size_t> unassigned;                  // placements on no footprint
  std::map<std::string, int32_t> footprint_of_id;
  std::vector<Component> library;
  // What the readers left out, so the report accounts for it: placements by index (a
  // placeholder holding what was legible sits at that index of `placements`, so indices
  // are the file's feature indices), footprints by id, and every warning, as printed.
  std::map<size_t, std::string> unread_placements;
  std::map<std::string, std::string> skipped_footprints;
  std::vector<std::string> input_warnings;
};

// Reads the tile set (each tile's extent), the footprints, the placements and the library,
// and assigns placements to footprints. Diagnostics go to stderr (warnings only with
// `warnings`: the other ranks of an MPI run would repeat rank 0's). False on errors.
bool prepare_inputs(DistrictInputs& in, const RunOptions& o, bool warnings = true);

struct Part;  // parts.hpp: a shard of the district

// The flow graph over `part` (null: the whole district) into o.out; a part also writes
// shard.json, last. Returns the exit status. `start`: for the report's wall seconds.
int run_part(const DistrictInputs& in, const RunOptions& o, const Part* part,
             Clock::time_point start);

// inputs as report.json and the journal state them (and resume compares).
nlohmann::ordered_json inputs_json(const RunOptions& o);

// OUT/tileset.json over every GLB OUT/journal.jsonl lists. False (said on stderr) when it
// cannot be built or written.
bool write_tileset_from_journal(const std::filesystem::path& out);

// The closing line on stdout: "<what> complete: N of M placements fused ..." or
// "<what> INCOMPLETE: ...".
void print_summary(const std::string& what, bool complete, const run_report::Totals& totals,
                   size_t unreadable_tiles, const std::filesystem::path& out);

#ifdef SEMANTICMESH_HAVE_MPI
// `run --mpi` (mpi_driver.cpp): every rank of MPI_COMM_WORLD takes blocks from rank 0
// until none are left, each into OUT/parts/block-<b>/; rank 0 merges the parts into OUT.
int run_mpi_job(const RunOptions& o);
#endif

}  // namespace semanticmesh::pipeline
