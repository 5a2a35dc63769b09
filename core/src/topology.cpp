#include "semanticmesh/core/topology.hpp"

#include <algorithm>

#include "union_find.hpp"

namespace semanticmesh {
namespace {

struct EdgeUse {
  int32_t lo, hi;  // vertex ids, lo < hi
  int32_t face;
  int8_t corner_lo, corner_hi;  // corner of `face` at lo and at hi
  bool forward;                 // the face traverses lo -> hi
};

bool is_degenerate(const Tri& t) {
  return t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
}

// Walks directed border edges into chains: each chain ends where it started (a loop) or
// where no unused edge leaves its last vertex (an open chain).
std::vector<std::vector<int32_t>> walk_border(std::vector<std::pair<int32_t, int32_t>> border) {
  std::sort(border.begin(), border.end());
  std::vector<bool> used(border.size(), false);
  auto first_unused_from = [&](int32_t v) -> int64_t {
    auto it = std::lower_bound(border.begin(), border.end(), std::make_pair(v, INT32_MIN));
    for (; it != border.end() && it->first == v; ++it) {
      const auto idx = it - border.begin();
      if (!used[idx]) return idx;
    }
    return -1;
  };
  std::vector<std::vector<int32_t>> loops;
  for (size_t s = 0; s < border.size(); ++s) {
    if (used[s]) continue;
    std::vector<int32_t>& loop = loops.emplace_back();
    int64_t h = static_cast<int64_t>(s);
    while (true) {
      used[h] = true;
      loop.push_back(border[h].first);
      const int32_t v = border[h].second;
      if (v == border[s].first) break;
      h = first_unused_from(v);
      if (h < 0) {
        loop.push_back(v);
        break;
      }
    }
  }
  return loops;
}

// Border edges of the soup, directed against their face: (b, a) for a face edge a -> b.
std::vector<std::pair<int32_t, int32_t>> border_edges(const MeshSoup& soup) {
  std::vector<std::array<int32_t, 3>> uses;  // lo, hi, forward
  for (const Tri& t : soup.triangles) {
    if (is_degenerate(t)) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      uses.push_back({std::min(a, b), std::max(a, b), a < b ? 1 : 0});
    }
  }
  std::sort(uses.begin(), uses.end());
  std::vector<std::pair<int32_t, int32_t>> border;
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j][0] == uses[i][0] && uses[j][1] == uses[i][1])
      ++j;
    if (j - i == 1) {
      const auto& u = uses[i];
      border.push_back(u[2] ? std::make_pair(u[1], u[0]) : std::make_pair(u[0], u[1]));
    }
    i = j;
  }
  return border;
}

}  // namespace

// Counts are computed on the soup by sorting edge uses, so they exist for any input.
// Border loops: border edges are walked as chains against their face's orientation; a
// walk ends when it comes back to where it started (a loop) or finds no way on (an open
// chain, which only inconsistent orientation produces); both count as one loop. Where
// two loops touch at a pinched vertex the walk may join them differently, but the count
// is the same as after splitting that vertex.
TopologyReport analyze_topology(const MeshSoup& soup) {
  TopologyReport r;
  const auto& tris = soup.triangles;
  const size_t n = tris.size();

  std::vector<std::array<int32_t, 3>> sorted_faces;
  std::vector<EdgeUse> uses;
  uses.reserve(3 * n);
  sorted_faces.reserve(n);
  for (size_t f = 0; f < n; ++f) {
    const Tri& t = tris[f];
    if (is_degenerate(t)) {
      ++r.degenerate_faces;
      continue;
    }
    Tri s = t;
    std::sort(s.begin(), s.end());
    sorted_faces.push_back(s);
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3];
      const auto ka = static_cast<int8_t>(k), kb = static_cast<int8_t>((k + 1) % 3);
      if (a < b)
        uses.push_back({a, b, static_cast<int32_t>(f), ka, kb, true});
      else
        uses.push_back({b, a, static_cast<int32_t>(f), kb, ka, false});
    }
  }
  std::sort(sorted_faces.begin(), sorted_faces.end());
  for (size_t i = 1; i < sorted_faces.size(); ++i) {
    if (sorted_faces[i] == sorted_faces[i - 1]) ++r.duplicate_faces;
  }
  std::sort(uses.begin(), uses.end(), [](const EdgeUse& x, const EdgeUse& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.face < y.face;
  });

  // Corners (3 f + k) around a vertex are joined across manifold edges; the number of
  // groups left at a vertex is its number of fans.
  detail::UnionFind corners(3 * n);
  std::vector<std::pair<int32_t, int32_t>> border;  // directed: against the face
  for (size_t i = 0; i < uses.size();) {
    size_t j = i;
    while (j < uses.size() && uses[j].lo == uses[i].lo && uses[j].hi == uses[i].hi)
      ++j;
    const size_t count = j - i;
    ++r.edges;
    if (count == 1) {
      ++r.border_edges;
      const EdgeUse& u = uses[i];
      border.push_back(u.forward ? std::make_pair(u.hi, u.lo) : std::make_pair(u.lo, u.hi));
    } else if (count == 2) {
      const EdgeUse& a = uses[i];
      const EdgeUse& b = uses[i + 1];
      if (a.forward == b.forward) ++r.inconsistent_edges;
      corners.unite(3 * a.face + a.corner_lo, 3 * b.face + b.corner_lo);
      corners.unite(3 * a.face + a.corner_hi, 3 * b.face + b.corner_hi);
    } else {
      ++r.non_manifold_edges;
    }
    i = j;
  }

  std::vector<uint32_t> fans(soup.positions.size(), 0);
  detail::UnionFind vertices(soup.positions.size());
  for (size_t f = 0; f < n; ++f) {
    const Tri& t = tris[f];
    if (is_degenerate(t)) {
      for (int k = 0; k < 3; ++k)
        fans[t[k]] = std::max(fans[t[k]], 1u);
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const auto c = static_cast<uint32_t>(3 * f + k);
      if (corners.find(c) == c) ++fans[t[k]];
    }
    vertices.unite(t[0], t[1]);
    vertices.unite(t[1], t[2]);
  }
  for (size_t v = 0; v < fans.size(); ++v) {
    if (fans[v] == 0) {
      ++r.isolated_vertices;
    } else {
      if (fans[v] > 1) ++r.non_manifold_vertices;
      if (vertices.find(static_cast<uint32_t>(v)) == v) ++r.components;
    }
  }

  r.border_loops = walk_border(std::move(border)).size();
  return r;
}

std::vector<std::vector<int32_t>> border_loops(const MeshSoup& soup) {
  return walk_border(border_edges(soup));
}

}  // namespace semanticmesh
