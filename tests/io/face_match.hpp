#pragma once
// Comparing two soups' triangles as sets (internal to the tests): whether one holds the
// other's faces, each matched once with its winding, positions and texture coordinates
// within tolerances - for meshes another program wrote from ours (OSGB, glTF), whose
// triangle and vertex order differ.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::testing {

struct Corner {
  Vec3 p;
  Vec2 uv;
};
using Face = std::array<Corner, 3>;

inline std::vector<Face> faces_of(const MeshSoup& s) {
  std::vector<Face> out;
  for (size_t f = 0; f < s.triangles.size(); ++f) {
    Face face;
    for (int k = 0; k < 3; ++k) {
      face[k].p = s.positions[s.triangles[f][k]];
      const int32_t t = s.triangle_texcoords.empty() ? kNone : s.triangle_texcoords[f][k];
      face[k].uv = t == kNone ? Vec2{0, 0} : s.texcoords[t];
    }
    out.push_back(face);
  }
  return out;
}

// Whether `actual` holds `expected`'s triangles (each matched once, corners in the same
// cyclic order - the winding kept), positions within `dp` metres and texcoords within `duv`.
// Matched through a grid of centroids, so near-equal floats cannot break a sort order.
inline ::testing::AssertionResult same_faces(const MeshSoup& expected, const MeshSoup& actual,
                                             double dp, double duv) {
  const std::vector<Face> want = faces_of(expected), have = faces_of(actual);
  if (want.size() != have.size())
    return ::testing::AssertionFailure()
           << want.size() << " triangles expected, " << have.size() << " read";
  constexpr double kCell = 0.05;
  auto centroid_cell = [&](const Face& f) {
    std::array<int64_t, 3> c;
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<int64_t>(std::floor((f[0].p[k] + f[1].p[k] + f[2].p[k]) / 3 / kCell));
    return c;
  };
  std::map<std::array<int64_t, 3>, std::vector<size_t>> grid;
  for (size_t i = 0; i < have.size(); ++i)
    grid[centroid_cell(have[i])].push_back(i);
  std::vector<bool> used(have.size(), false);
  auto close = [&](const Face& a, const Face& b, int rot) {
    for (int k = 0; k < 3; ++k) {
      const Corner &x = a[k], &y = b[(k + rot) % 3];
      for (int c = 0; c < 3; ++c) {
        if (std::abs(x.p[c] - y.p[c]) > dp) return false;
      }
      for (int c = 0; c < 2; ++c) {
        if (std::abs(x.uv[c] - y.uv[c]) > duv) return false;
      }
    }
    return true;
  };
  for (size_t i = 0; i < want.size(); ++i) {
    const auto c = centroid_cell(want[i]);
    bool found = false;
    for (int dx = -1; dx <= 1 && !found; ++dx) {
      for (int dy = -1; dy <= 1 && !found; ++dy) {
        for (int dz = -1; dz <= 1 && !found; ++dz) {
          const auto it = grid.find({c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == grid.end()) continue;
          for (size_t j : it->second) {
            if (used[j]) continue;
            for (int rot = 0; rot < 3 && !found; ++rot) {
              if (close(want[i], have[j], rot)) found = used[j] = true;
            }
            if (found) break;
          }
        }
      }
    }
    if (!found) {
      const Corner& a = want[i][0];
      return ::testing::AssertionFailure()
             << "triangle " << i << " (first corner " << a.p[0] << ", " << a.p[1] << ", " << a.p[2]
             << " uv " << a.uv[0] << ", " << a.uv[1] << ") has no match within " << dp << " m / "
             << duv;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace semanticmesh::testing
