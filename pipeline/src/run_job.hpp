#pragma once
// The district job behind `semanticmesh run` (internal to pipeline): tiles -> split ->
// buildings -> fusion -> outputs, as a TBB flow graph with bounded memory, a journal for
// resuming, and a report of every placement.

#include <string>
#include <vector>

#include "semanticmesh/fusion/fuser.hpp"
#include "semanticmesh/tiling/split.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {

struct RunOptions {
  TilesetArgs tiles;
  std::string footprints, placements, library, out;
  std::string id_field = "id", layer;
  int threads = 0;  // 0: all cores
  bool resume = false;
  tiling::SplitOptions split;
  fusion::FuseOptions fuse;
  // Metres: a placement without a building id goes to the footprint its centre lies in or
  // this close to.
  double placement_tolerance = 2.0;
};

// Runs the job; returns the exit status (0 complete, 1 inputs prevented parts of it).
int run_district_job(const RunOptions& options);

}  // namespace semanticmesh::pipeline
