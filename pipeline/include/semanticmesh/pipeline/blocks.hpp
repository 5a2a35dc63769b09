#pragma once
// The district cut into blocks for runs on many machines (`run --shard K/N`, `run --mpi`,
// `merge`). A block is a run of consecutive tiles of the Splitter's visit order (rows of
// tiles, boustrophedon: a run is a compact strip). Each footprint belongs to exactly one
// block: the block of the first tile under it, in visit order; footprints under no tile,
// and placements on no footprint, belong to block 0, so each is reported exactly once. A
// run over some blocks reads their tiles plus the tiles under the buildings they own
// (extra tiles), writes the remainders of its own tiles only and the buildings it owns
// only. Everything here is a pure function of the visit order and the footprint-tile
// incidence, so every process computes the same partition.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::pipeline {

// Shard K of N, 0-based: the shards of a three-way split are 0/3, 1/3 and 2/3.
struct ShardSpec {
  size_t index = 0, count = 1;
};

// "K/N" -> {K, N}; an error names what is wrong (not two numbers, N = 0, K >= N).
Result<ShardSpec> parse_shard(const std::string& text);
std::string to_string(const ShardSpec& s);  // "K/N"

struct BlockPartition {
  size_t block_tiles = 0;
  size_t blocks = 0;                                    // ceil(tiles / block_tiles), at least 1
  std::vector<size_t> block_of_tile;                    // per tile
  std::vector<size_t> block_of_footprint;               // per footprint
  std::vector<std::vector<size_t>> tiles_of_block;      // per block, in visit order
  std::vector<std::vector<size_t>> tiles_of_footprint;  // per footprint, ascending
};

// `visit_order`: every tile index once (Splitter::visit_order()); `footprints_of_tile`:
// per tile, the footprints whose box meets it (Splitter::footprints_of_tile);
// `block_tiles` >= 1.
BlockPartition partition_blocks(const std::vector<size_t>& visit_order,
                                const std::vector<std::vector<int32_t>>& footprints_of_tile,
                                size_t footprints, size_t block_tiles);

// The blocks of shard K of N: [K*B/N, (K+1)*B/N) (empty when N > B and K falls between).
std::pair<size_t, size_t> shard_blocks(size_t blocks, const ShardSpec& shard);

// What one run reads and writes.
struct Selection {
  std::vector<char> own_tile;       // per tile: its remainder is this run's
  std::vector<char> read_tile;      // per tile: read (own, or under an owned building)
  std::vector<char> own_footprint;  // per footprint: its building is this run's
  bool own_unassigned = true;       // placements on no footprint (block 0's)
  size_t own_tiles = 0, extra_tiles = 0, own_footprints = 0;
};

// The whole district: a one-process run.
Selection select_all(size_t tiles, size_t footprints);
// Blocks [first, end) of the partition.
Selection select_blocks(const BlockPartition& partition, size_t first, size_t end);

}  // namespace semanticmesh::pipeline
