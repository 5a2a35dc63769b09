#pragma once
// Hashing positions by their exact bits (internal to core): "duplicate" means
// bit-identical here; tolerance welding is a tiling concern.

#include <bit>
#include <cstdint>
#include <functional>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::detail {

struct PositionHash {
  size_t operator()(const Vec3& p) const {
    uint64_t h = 0xcbf29ce484222325ull;
    for (double c : p) {
      // +0.0 and -0.0 compare equal, so they must hash equal.
      const uint64_t bits = c == 0.0 ? 0 : std::bit_cast<uint64_t>(c);
      h = (h ^ bits) * 0x100000001b3ull;
      h ^= h >> 29;
    }
    return static_cast<size_t>(h);
  }
};

}  // namespace semanticmesh::detail
