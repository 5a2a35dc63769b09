#pragma once
// The district job (`semanticmesh run`) as a function, for the command line and the
// benchmarks: tiles -> split -> buildings -> fusion -> outputs, as a TBB flow graph with
// bounded memory, a journal for resuming, and a report of every placement.

#include <string>

#include "semanticmesh/fusion/fuser.hpp"
#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::pipeline {

struct TilesetArgs {
  std::string tiles, srs, origin;  // a tile set folder, or one mesh with its CRS and origin
  int lod = -1;                    // < 0: root OBJs
};

struct RunOptions {
  TilesetArgs tiles;
  std::string footprints, placements, library, out;  // library empty: the shipped one
  std::string id_field = "id", layer;
  int threads = 0;  // 0: all cores
  bool resume = false;
  bool quiet = false;  // no progress on stderr, no summary line on stdout
  // Outputs: buildings and remainders as OBJ and/or GLB; tileset.json (3D Tiles 1.1) over
  // the GLBs.
  bool obj = true, glb = false, tiles3d = false;
  tiling::SplitOptions split;
  fusion::FuseOptions fuse;
  // Metres: a placement without a building id goes to the footprint its centre lies in or
  // this close to.
  double placement_tolerance = 2.0;
};

// Runs the job; returns the exit status (0 complete, 1 inputs prevented parts of it).
int run_district_job(const RunOptions& options);

}  // namespace semanticmesh::pipeline
