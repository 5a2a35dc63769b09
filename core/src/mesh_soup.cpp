#include "semanticmesh/core/mesh_soup.hpp"

#include <algorithm>

namespace semanticmesh {

void MeshSoup::add_triangle(const Tri& t, int32_t material, int32_t group, const Tri& uv,
                            const Tri& normal) {
  triangles.push_back(t);
  triangle_texcoords.push_back(uv);
  triangle_normals.push_back(normal);
  face_material.push_back(material);
  face_group.push_back(group);
}

int32_t MeshSoup::group_index(const std::string& name) {
  for (size_t i = 0; i < groups.size(); ++i) {
    if (groups[i].name == name) return static_cast<int32_t>(i);
  }
  groups.push_back(parse_group_name(name));
  return static_cast<int32_t>(groups.size() - 1);
}

Bounds bounds(const MeshSoup& soup) {
  Bounds b;
  for (const Vec3& p : soup.positions) {
    if (b.empty) {
      b.min = b.max = p;
      b.empty = false;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      b.min[k] = std::min(b.min[k], p[k]);
      b.max[k] = std::max(b.max[k], p[k]);
    }
  }
  return b;
}

std::string check_invariants(const MeshSoup& soup) {
  const size_t n = soup.triangles.size();
  if (soup.triangle_texcoords.size() != n || soup.triangle_normals.size() != n ||
      soup.face_material.size() != n || soup.face_group.size() != n) {
    return "per-face arrays differ in size from the triangle array";
  }
  auto in_range = [](int32_t i, size_t size, bool optional) {
    return (optional && i == kNone) || (i >= 0 && static_cast<size_t>(i) < size);
  };
  for (size_t f = 0; f < n; ++f) {
    for (int k = 0; k < 3; ++k) {
      if (!in_range(soup.triangles[f][k], soup.positions.size(), false))
        return "face " + std::to_string(f) + ": position index out of range";
      if (!in_range(soup.triangle_texcoords[f][k], soup.texcoords.size(), true))
        return "face " + std::to_string(f) + ": texture coordinate index out of range";
      if (!in_range(soup.triangle_normals[f][k], soup.normals.size(), true))
        return "face " + std::to_string(f) + ": normal index out of range";
    }
    if (!in_range(soup.face_material[f], soup.materials.size(), true))
      return "face " + std::to_string(f) + ": material index out of range";
    if (!in_range(soup.face_group[f], soup.groups.size(), true))
      return "face " + std::to_string(f) + ": group index out of range";
  }
  return {};
}

}  // namespace semanticmesh

namespace semanticmesh {

bool Material::operator==(const Material& o) const {
  const bool same_bytes = texture_bytes == o.texture_bytes ||
                          (texture_bytes && o.texture_bytes && *texture_bytes == *o.texture_bytes);
  return same_bytes && name == o.name && diffuse == o.diffuse && texture == o.texture &&
         texture_options == o.texture_options && texture_path == o.texture_path &&
         other_statements == o.other_statements;
}

}  // namespace semanticmesh
