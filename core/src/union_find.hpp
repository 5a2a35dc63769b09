#pragma once
// Disjoint sets with path halving; internal to core (topology, repair).

#include <cstdint>
#include <numeric>
#include <vector>

namespace semanticmesh::detail {

class UnionFind {
 public:
  explicit UnionFind(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent_[x] != x) {
      parent_[x] = parent_[parent_[x]];
      x = parent_[x];
    }
    return x;
  }
  void unite(uint32_t a, uint32_t b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[a < b ? b : a] = a < b ? a : b;  // smaller root wins: deterministic
  }

 private:
  std::vector<uint32_t> parent_;
};

}  // namespace semanticmesh::detail
