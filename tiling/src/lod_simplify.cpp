#include "semanticmesh/tiling/lod_simplify.hpp"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <tuple>
#include <unordered_map>
#include <vector>

namespace semanticmesh::tiling {
namespace {

// Each position to the first earlier one within `distance` (itself when none): a grid of
// `distance` cells, the 27 around a point searched, in input order - deterministic. A
// cell holds the head of a list threaded through `next` (not a vector of its own: at a
// millimetre nearly every position has its own cell, and a level welds 100k and more).
std::vector<int32_t> weld(const std::vector<Vec3>& positions, double distance, size_t& welded) {
  std::vector<int32_t> rep(positions.size());
  welded = 0;
  if (!(distance > 0)) {
    for (size_t i = 0; i < rep.size(); ++i)
      rep[i] = static_cast<int32_t>(i);
    return rep;
  }
  struct CellHash {
    size_t operator()(const std::array<int64_t, 3>& c) const {
      return static_cast<size_t>(c[0] * 73856093) ^ static_cast<size_t>(c[1] * 19349663) ^
             static_cast<size_t>(c[2] * 83492791);
    }
  };
  std::unordered_map<std::array<int64_t, 3>, int32_t, CellHash> cells;
  cells.reserve(positions.size());
  std::vector<int32_t> next(positions.size(), -1);
  const double d2 = distance * distance;
  for (size_t i = 0; i < positions.size(); ++i) {
    const Vec3& p = positions[i];
    std::array<int64_t, 3> cell{};
    for (int k = 0; k < 3; ++k)
      cell[k] = static_cast<int64_t>(std::floor(p[k] / distance));
    int32_t found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == cells.end()) continue;
          for (int32_t j = it->second; j >= 0; j = next[j]) {
            const Vec3& q = positions[j];
            const double e = (p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) +
                             (p[2] - q[2]) * (p[2] - q[2]);
            if (e <= d2 && (found < 0 || j < found)) found = j;
          }
        }
      }
    }
    if (found >= 0) {
      rep[i] = found;
      ++welded;
    } else {
      rep[i] = static_cast<int32_t>(i);
      const auto [it, added] = cells.try_emplace(cell, static_cast<int32_t>(i));
      if (!added) {
        next[i] = it->second;
        it->second = static_cast<int32_t>(i);
      }
    }
  }
  return rep;
}

// A corner as meshoptimizer sees a vertex: a position and what may not blend across.
struct Corner {
  int32_t position;
  int32_t texcoord;  // the first texcoord index with this value, or kNone
  int32_t material;
  int32_t group;
  bool operator==(const Corner&) const = default;
};

struct CornerHash {
  size_t operator()(const Corner& c) const {
    uint64_t h = static_cast<uint32_t>(c.position);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<uint32_t>(c.texcoord);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<uint32_t>(c.material);
    h = h * 0x9E3779B97F4A7C15ull + static_cast<uint32_t>(c.group);
    return static_cast<size_t>(h ^ (h >> 29));
  }
};

struct Vec2Hash {
  size_t operator()(const Vec2& v) const {
    uint64_t a = 0, b = 0;
    std::memcpy(&a, &v[0], 8);
    std::memcpy(&b, &v[1], 8);
    const uint64_t h = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull + (a << 6));
    return static_cast<size_t>(h ^ (h >> 31));
  }
};

}  // namespace

SimplifiedSoup simplify_soup(const MeshSoup& soup, const SimplifyOptions& options) {
  SimplifiedSoup out;
  // The maps below live only as long as they are needed: a level of detail simplifies
  // 500k faces, and meshoptimizer's own structures come on top of what is left.
  std::vector<int32_t> rep = weld(soup.positions, options.weld_distance, out.welded_positions);
  // Texture coordinates with equal values are one (readers duplicate them per vertex).
  std::vector<int32_t> uv_rep(soup.texcoords.size());
  {
    std::unordered_map<Vec2, int32_t, Vec2Hash> uv_index;
    uv_index.reserve(soup.texcoords.size());
    for (size_t i = 0; i < soup.texcoords.size(); ++i)
      uv_rep[i] = uv_index.emplace(soup.texcoords[i], static_cast<int32_t>(i)).first->second;
  }

  std::vector<Corner> vertices;
  std::vector<uint32_t> indices;
  indices.reserve(3 * soup.face_count());
  std::unordered_map<Corner, uint32_t, CornerHash> vertex_of;
  vertex_of.reserve(soup.positions.size() * 2);
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const Tri& t = soup.triangles[f];
    const int32_t a = rep[t[0]], b = rep[t[1]], c = rep[t[2]];
    if (a == b || b == c || a == c) continue;  // welded flat
    for (int k = 0; k < 3; ++k) {
      const int32_t uv =
          f < soup.triangle_texcoords.size() && soup.triangle_texcoords[f][k] != kNone
              ? uv_rep[soup.triangle_texcoords[f][k]]
              : kNone;
      const Corner corner{rep[t[k]], uv, soup.face_material[f], soup.face_group[f]};
      const auto [it, added] = vertex_of.emplace(corner, static_cast<uint32_t>(vertices.size()));
      if (added) vertices.push_back(corner);
      indices.push_back(it->second);
    }
  }
  decltype(vertex_of)().swap(vertex_of);  // swapped with empty ones: their memory freed
  std::vector<int32_t>().swap(rep);
  std::vector<int32_t>().swap(uv_rep);
  // Floats about the middle, so they keep the soup's precision (a district is kilometres
  // at most: float32 there is under a millimetre).
  const Bounds box = bounds(soup);
  const Vec3 mid{0.5 * (box.min[0] + box.max[0]), 0.5 * (box.min[1] + box.max[1]),
                 0.5 * (box.min[2] + box.max[2])};
  std::vector<float> xyz(3 * vertices.size());
  for (size_t v = 0; v < vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k)
      xyz[3 * v + k] = static_cast<float>(soup.positions[vertices[v].position][k] - mid[k]);
  }
  std::vector<uint32_t> kept(indices.size());
  float result_error = 0;
  size_t count = 0;
  if (!indices.empty()) {
    const float scale = meshopt_simplifyScale(xyz.data(), vertices.size(), 3 * sizeof(float));
    const float relative = scale > 0 ? static_cast<float>(options.max_error / scale) : 0.0f;
    count = meshopt_simplify(kept.data(), indices.data(), indices.size(), xyz.data(),
                             vertices.size(), 3 * sizeof(float), /*target_index_count=*/0, relative,
                             options.lock_border ? meshopt_SimplifyLockBorder : 0, &result_error);
    out.estimated_error = static_cast<double>(result_error) * scale;
  }

  MeshSoup& s = out.soup;
  s.materials = soup.materials;
  s.material_libraries = soup.material_libraries;
  s.groups = soup.groups;
  s.frame = soup.frame;
  std::vector<int32_t> new_position(soup.positions.size(), kNone);
  std::vector<int32_t> new_uv(soup.texcoords.size(), kNone);
  for (size_t i = 0; i + 2 < count; i += 3) {
    Tri t{}, uv{kNone, kNone, kNone};
    for (int k = 0; k < 3; ++k) {
      const Corner& c = vertices[kept[i + k]];
      if (new_position[c.position] == kNone) {
        new_position[c.position] = static_cast<int32_t>(s.positions.size());
        s.positions.push_back(soup.positions[c.position]);
      }
      t[k] = new_position[c.position];
      if (c.texcoord != kNone) {
        if (new_uv[c.texcoord] == kNone) {
          new_uv[c.texcoord] = static_cast<int32_t>(s.texcoords.size());
          s.texcoords.push_back(soup.texcoords[c.texcoord]);
        }
        uv[k] = new_uv[c.texcoord];
      }
    }
    // Collapses run along seams, so the corners share material and group; the first's.
    const Corner& first = vertices[kept[i]];
    s.add_triangle(t, first.material, first.group, uv);
  }
  return out;
}

}  // namespace semanticmesh::tiling
