#pragma once
// The district job (`semanticmesh run`) as a function, for the command line and the
// benchmarks: tiles -> split -> buildings -> fusion -> outputs, as a TBB flow graph with
// bounded memory, a journal for resuming, and a report of every placement.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/fusion/fuse_options.hpp"
#include "semanticmesh/pipeline/blocks.hpp"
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
  // A building with more faces is not fused (its fusion would hold about 1 kB a face on
  // every thread): it is written as split, its placements failed "skipped: too large".
  // 0: sized for the machine (physical memory / threads / 4 kB).
  size_t max_building_faces = 0;
  // Runs on many machines (blocks.hpp): `shard` processes shard K of N of the district's
  // blocks of `block_tiles` tiles into `out`, with a shard.json for `merge`; `mpi` (under
  // mpirun) has rank 0 hand out blocks to every rank and merge their parts into `out`.
  std::optional<ShardSpec> shard;
  size_t block_tiles = 16;
  bool mpi = false;
  double mpi_timeout = 60;  // seconds: a rank that says nothing this long is taken for dead
};

// Runs the job; returns the exit status (0 complete, 1 inputs prevented parts of it).
int run_district_job(const RunOptions& options);

// Combines the output folders of shards 0/N .. N-1/N of one district into `out`, with the
// files, journal, report.json, components.csv and tileset.json a one-process run writes.
// Returns 0 (complete), 1 (the merged run is incomplete, or a file could not be written)
// or 2 (a shard is missing, given twice, unfinished or of another run: the message names
// it).
int merge_shards(const std::vector<std::string>& shards, const std::string& out, bool quiet);

}  // namespace semanticmesh::pipeline
