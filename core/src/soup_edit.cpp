#include "semanticmesh/core/soup_edit.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "position_hash.hpp"
#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh {
namespace {

// Renames the corners of one face into `to`, copying each attribute on first use.
template <class T>
Tri remap(const Tri& corners, const std::vector<T>& from, std::vector<T>& to,
          std::vector<int32_t>& ids) {
  Tri renamed{kNone, kNone, kNone};
  for (int c = 0; c < 3; ++c) {
    const int32_t old = corners[c];
    if (old == kNone) continue;
    if (ids[old] == kNone) {
      ids[old] = static_cast<int32_t>(to.size());
      to.push_back(from[old]);
    }
    renamed[c] = ids[old];
  }
  return renamed;
}

Tri shifted(Tri t, size_t by) {
  for (int32_t& i : t) {
    if (i != kNone) i += static_cast<int32_t>(by);
  }
  return t;
}

}  // namespace

MeshSoup select_faces(const MeshSoup& soup, const std::vector<char>& keep) {
  MeshSoup out;
  out.materials = soup.materials;
  out.material_libraries = soup.material_libraries;
  out.groups = soup.groups;
  out.frame = soup.frame;
  std::vector<int32_t> position_ids(soup.positions.size(), kNone);
  std::vector<int32_t> texcoord_ids(soup.texcoords.size(), kNone);
  std::vector<int32_t> normal_ids(soup.normals.size(), kNone);
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    if (!keep[f]) continue;
    const Tri t = remap(soup.triangles[f], soup.positions, out.positions, position_ids);
    const Tri uv = remap(soup.triangle_texcoords[f], soup.texcoords, out.texcoords, texcoord_ids);
    const Tri n = remap(soup.triangle_normals[f], soup.normals, out.normals, normal_ids);
    out.add_triangle(t, soup.face_material[f], soup.face_group[f], uv, n);
  }
  return out;
}

void append_soup(MeshSoup& to, const MeshSoup& from) {
  std::map<std::string, int32_t> material_of, group_of;
  for (size_t m = 0; m < to.materials.size(); ++m)
    material_of.emplace(to.materials[m].name, static_cast<int32_t>(m));
  std::vector<int32_t> material(from.materials.size());
  for (size_t m = 0; m < from.materials.size(); ++m) {
    auto [it, fresh] =
        material_of.emplace(from.materials[m].name, static_cast<int32_t>(to.materials.size()));
    if (fresh) to.materials.push_back(from.materials[m]);
    material[m] = it->second;
  }
  for (const std::string& lib : from.material_libraries) {
    if (std::find(to.material_libraries.begin(), to.material_libraries.end(), lib) ==
        to.material_libraries.end())
      to.material_libraries.push_back(lib);
  }
  std::vector<int32_t> group(from.groups.size());
  for (size_t g = 0; g < from.groups.size(); ++g) {
    const int32_t before = static_cast<int32_t>(to.groups.size());
    group[g] = to.group_index(from.groups[g].name);
    if (group[g] == before) to.groups[group[g]] = from.groups[g];
  }
  const size_t p0 = to.positions.size(), t0 = to.texcoords.size(), n0 = to.normals.size();
  to.positions.insert(to.positions.end(), from.positions.begin(), from.positions.end());
  to.texcoords.insert(to.texcoords.end(), from.texcoords.begin(), from.texcoords.end());
  to.normals.insert(to.normals.end(), from.normals.begin(), from.normals.end());
  for (size_t f = 0; f < from.triangles.size(); ++f) {
    const int32_t m = from.face_material[f], g = from.face_group[f];
    to.add_triangle(shifted(from.triangles[f], p0), m == kNone ? kNone : material[m],
                    g == kNone ? kNone : group[g], shifted(from.triangle_texcoords[f], t0),
                    shifted(from.triangle_normals[f], n0));
  }
}

double triangle_area(const MeshSoup& soup, size_t f) {
  const Tri& t = soup.triangles[f];
  const Vec3& a = soup.positions[t[0]];
  return 0.5 * norm(cross(sub(soup.positions[t[1]], a), sub(soup.positions[t[2]], a)));
}

size_t merge_identical_positions(MeshSoup& soup) {
  std::unordered_map<Vec3, int32_t, detail::PositionHash> first;
  first.reserve(soup.positions.size());
  std::vector<int32_t> to(soup.positions.size());
  std::vector<Vec3> kept;
  kept.reserve(soup.positions.size());
  for (size_t i = 0; i < soup.positions.size(); ++i) {
    const auto [it, fresh] =
        first.try_emplace(soup.positions[i], static_cast<int32_t>(kept.size()));
    if (fresh) kept.push_back(soup.positions[i]);
    to[i] = it->second;
  }
  const size_t merged = soup.positions.size() - kept.size();
  if (merged == 0) return 0;
  soup.positions = std::move(kept);
  for (Tri& t : soup.triangles)
    for (int32_t& v : t)
      v = to[v];
  return merged;
}

}  // namespace semanticmesh
