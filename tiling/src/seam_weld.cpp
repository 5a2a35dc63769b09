#include "seam_weld.hpp"

#include <cmath>
#include <unordered_map>

#include "semanticmesh/core/soup_edit.hpp"

namespace semanticmesh::tiling::detail {
namespace {

struct Cell {
  int64_t x, y, z;
  bool operator==(const Cell&) const = default;
};
struct CellHash {
  size_t operator()(const Cell& c) const {
    return static_cast<size_t>(c.x * 73856093) ^ static_cast<size_t>(c.y * 19349663) ^
           static_cast<size_t>(c.z * 83492791);
  }
};

}  // namespace

WeldResult weld_seams(MeshSoup& soup, const std::vector<int32_t>& piece, double tolerance) {
  WeldResult result;
  // A grid of cells one tolerance wide: a match is in the 27 cells around a position.
  std::unordered_map<Cell, std::vector<int32_t>, CellHash> grid;
  auto cell_of = [&](const Vec3& p) {
    return Cell{static_cast<int64_t>(std::floor(p[0] / tolerance)),
                static_cast<int64_t>(std::floor(p[1] / tolerance)),
                static_cast<int64_t>(std::floor(p[2] / tolerance))};
  };
  std::vector<int32_t> into(soup.positions.size());
  for (size_t v = 0; v < soup.positions.size(); ++v) {
    const Vec3& p = soup.positions[v];
    const Cell c = cell_of(p);
    // The nearest earlier position of another piece: the first one within reach could be
    // a vertex of its own piece that merely lies close to the seam.
    int32_t match = kNone;
    double best = tolerance;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = grid.find({c.x + dx, c.y + dy, c.z + dz});
          if (it == grid.end()) continue;
          for (int32_t w : it->second) {
            const Vec3& q = soup.positions[w];
            const double d = std::hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);
            if (piece[w] != piece[v] && (d < best || (d == best && match == kNone))) {
              best = d;
              match = w;
            }
          }
        }
      }
    }
    if (match != kNone) {
      into[v] = match;
      ++result.vertices_merged;
    } else {
      into[v] = static_cast<int32_t>(v);
      grid[c].push_back(static_cast<int32_t>(v));
    }
  }
  std::vector<char> keep(soup.triangles.size(), 1);
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    Tri& t = soup.triangles[f];
    for (int32_t& v : t)
      v = into[v];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      keep[f] = 0;
      ++result.faces_collapsed;
    }
  }
  soup = select_faces(soup, keep);  // also drops the positions no face uses any more
  return result;
}

}  // namespace semanticmesh::tiling::detail
