#include "semanticmesh/pipeline/blocks.hpp"

#include <algorithm>
#include <charconv>
#include <limits>

namespace semanticmesh::pipeline {
namespace {

bool parse_count(std::string_view s, size_t& out) {
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && end == s.data() + s.size();
}

}  // namespace

Result<ShardSpec> parse_shard(const std::string& text) {
  const size_t slash = text.find('/');
  ShardSpec s;
  std::string what = "--shard '";
  what += text;
  what += "'";
  if (slash == std::string::npos ||
      !parse_count(std::string_view(text).substr(0, slash), s.index) ||
      !parse_count(std::string_view(text).substr(slash + 1), s.count)) {
    return make_error<ShardSpec>(
        "", 0, what + ": expected K/N, two whole numbers (shard K of N, 0-based: 0/3, 1/3, 2/3)");
  }
  if (s.count == 0) return make_error<ShardSpec>("", 0, what + ": N must be 1 or more");
  if (s.index >= s.count) {
    std::string m = what + ": K must be 0 to " + std::to_string(s.count - 1);
    m += " (shards are 0-based: the shards of ";
    m += std::to_string(s.count);
    m += " are 0/";
    m += std::to_string(s.count);
    m += " to ";
    m += std::to_string(s.count - 1);
    m += "/";
    m += std::to_string(s.count);
    m += ")";
    return make_error<ShardSpec>("", 0, m);
  }
  return make_result(std::move(s), {});
}

std::string to_string(const ShardSpec& s) {
  std::string out = std::to_string(s.index);
  out += '/';
  out += std::to_string(s.count);
  return out;
}

BlockPartition partition_blocks(const std::vector<size_t>& visit_order,
                                const std::vector<std::vector<int32_t>>& footprints_of_tile,
                                size_t footprints, size_t block_tiles) {
  BlockPartition p;
  p.block_tiles = std::max<size_t>(block_tiles, 1);
  const size_t tiles = visit_order.size();
  p.blocks = std::max<size_t>((tiles + p.block_tiles - 1) / p.block_tiles, 1);
  p.block_of_tile.assign(footprints_of_tile.size(), 0);
  p.tiles_of_block.resize(p.blocks);
  p.tiles_of_footprint.resize(footprints);
  // The position of each tile in the visit order: a footprint's first tile is the one
  // with the lowest.
  constexpr size_t kUnset = std::numeric_limits<size_t>::max();
  std::vector<size_t> position(footprints_of_tile.size(), kUnset);
  for (size_t i = 0; i < tiles; ++i) {
    const size_t k = visit_order[i];
    position[k] = i;
    p.block_of_tile[k] = i / p.block_tiles;
    p.tiles_of_block[i / p.block_tiles].push_back(k);
  }
  std::vector<size_t> first(footprints, kUnset);  // visit position of the first tile
  for (size_t k = 0; k < footprints_of_tile.size(); ++k) {
    for (int32_t f : footprints_of_tile[k]) {
      p.tiles_of_footprint[f].push_back(k);
      first[f] = std::min(first[f], position[k]);
    }
  }
  p.block_of_footprint.assign(footprints, 0);
  for (size_t f = 0; f < footprints; ++f) {
    if (first[f] != kUnset) p.block_of_footprint[f] = first[f] / p.block_tiles;
  }
  return p;
}

std::pair<size_t, size_t> shard_blocks(size_t blocks, const ShardSpec& shard) {
  // K * B cannot overflow: both are far below 2^32 in any district.
  return {shard.index * blocks / shard.count, (shard.index + 1) * blocks / shard.count};
}

Selection select_all(size_t tiles, size_t footprints) {
  Selection s;
  s.own_tile.assign(tiles, 1);
  s.read_tile.assign(tiles, 1);
  s.own_footprint.assign(footprints, 1);
  s.own_unassigned = true;
  s.own_tiles = tiles;
  s.own_footprints = footprints;
  return s;
}

Selection select_blocks(const BlockPartition& p, size_t first, size_t end) {
  Selection s;
  const size_t tiles = p.block_of_tile.size(), footprints = p.block_of_footprint.size();
  s.own_tile.assign(tiles, 0);
  s.read_tile.assign(tiles, 0);
  s.own_footprint.assign(footprints, 0);
  s.own_unassigned = first == 0 && end > 0;
  for (size_t b = first; b < end && b < p.blocks; ++b) {
    for (size_t k : p.tiles_of_block[b])
      s.own_tile[k] = s.read_tile[k] = 1;
  }
  for (size_t f = 0; f < footprints; ++f) {
    const size_t b = p.block_of_footprint[f];
    if (b < first || b >= end) continue;
    s.own_footprint[f] = 1;
    for (size_t k : p.tiles_of_footprint[f])
      s.read_tile[k] = 1;
  }
  for (size_t k = 0; k < tiles; ++k) {
    s.own_tiles += s.own_tile[k];
    s.extra_tiles += s.read_tile[k] && !s.own_tile[k];
  }
  for (size_t f = 0; f < footprints; ++f)
    s.own_footprints += s.own_footprint[f];
  return s;
}

}  // namespace semanticmesh::pipeline
