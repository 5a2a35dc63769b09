#pragma once
// The district job's pieces, shared by its drivers (internal to pipeline): one run of the
// flow graph over the whole district or a part of it (a shard, or one block of an MPI run)
// into one folder, and what every run and merge writes at the end.

#include <chrono>
#include <filesystem>
#include <string>

#include "district_inputs.hpp"
#include "run_report.hpp"
#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::pipeline {

using Clock = std::chrono::steady_clock;

struct Part;  // parts.hpp: a shard of the district

// The flow graph over `part` (null: the whole district) into o.out; a part also writes
// shard.json, last. `start`: for the report's wall seconds.
JobSummary run_part(const DistrictInputs& in, const RunOptions& o, const Part* part,
                    Clock::time_point start);

// OUT/tileset.json over every GLB OUT/journal.jsonl lists. False (said to `events`) when
// it cannot be built or written.
bool write_tileset_from_journal(const std::filesystem::path& out, const JobEvents& events);

// What a run or a merge that got as far as its report did.
JobSummary ran(const std::string& what, bool complete, const run_report::Totals& totals,
               size_t tiles_not_read_whole, const std::filesystem::path& out);

// `events` as they are, plus every error kept in `errors` (guarded: the job's threads say
// them at once); for JobSummary::errors.
JobEvents keeping_errors(const JobEvents& events, Diagnostics& errors);

// A job that did not get that far.
inline JobSummary stopped(JobStatus status) {
  JobSummary s;
  s.status = status;
  return s;
}

#ifdef SEMANTICMESH_HAVE_MPI
// `run --mpi` (mpi_driver.cpp): every rank of MPI_COMM_WORLD takes blocks from rank 0
// until none are left, each into OUT/parts/block-<b>/; rank 0 merges the parts into OUT.
JobSummary run_mpi_job(const RunOptions& o);
#endif

}  // namespace semanticmesh::pipeline
