#pragma once
// The split job (`semanticmesh split`): one mesh per building from a tile set, plus each
// tile's remainder and an account of where every face went (split.json) - what the
// district job hands to fusion, written out for inspection. Prints nothing.

#include <string>

#include "semanticmesh/pipeline/district_job.hpp"

namespace semanticmesh::pipeline {

struct SplitJobOptions {
  TilesetArgs tiles;
  std::string footprints, out, id_field = "id", layer;
  tiling::SplitOptions split;
  JobEvents events;  // diagnostics; a note per tile
};

struct SplitJobSummary {
  JobStatus status = JobStatus::NotRun;
  size_t tiles = 0, tiles_read = 0, buildings = 0, footprints_without_faces = 0;
};

SplitJobSummary run_split_job(const SplitJobOptions& options);

}  // namespace semanticmesh::pipeline
