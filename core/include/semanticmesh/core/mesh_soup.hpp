#pragma once
// The triangle soup the readers produce and the writers consume: indexed arrays with
// no connectivity, so any file - non-manifold, unoriented, with duplicates - can be held
// exactly as given. CGAL-free on purpose: the parsers compile fast and stay hot-loop
// simple. build_mesh() turns a (repaired) soup into the halfedge Mesh fusion works on.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/material.hpp"
#include "semanticmesh/core/semantic.hpp"
#include "semanticmesh/core/vec.hpp"

namespace semanticmesh {

struct MeshSoup {
  std::vector<Vec3> positions;
  std::vector<Vec2> texcoords;
  std::vector<Vec3> normals;

  // One entry per triangle in each array; corner indices of texcoords/normals are kNone
  // where the corner has none.
  std::vector<Tri> triangles;
  std::vector<Tri> triangle_texcoords;
  std::vector<Tri> triangle_normals;
  std::vector<int32_t> face_material;  // index into materials, or kNone
  std::vector<int32_t> face_group;     // index into groups, or kNone (no group)

  std::vector<Material> materials;
  std::vector<std::string> material_libraries;  // as named by mtllib, in order
  std::vector<SemanticGroup> groups;
  std::optional<LocalFrame> frame;  // from "# SRS:" / "# SRSOrigin:" comments when present

  size_t face_count() const { return triangles.size(); }
  size_t vertex_count() const { return positions.size(); }
  bool has_texcoords() const { return !texcoords.empty(); }

  // Appends a triangle with no attributes other than the ones given.
  void add_triangle(const Tri& t, int32_t material = kNone, int32_t group = kNone,
                    const Tri& uv = {kNone, kNone, kNone},
                    const Tri& normal = {kNone, kNone, kNone});
  // Index of the group with that name, adding it when new.
  int32_t group_index(const std::string& name);

  bool operator==(const MeshSoup&) const = default;
};

struct Bounds {
  Vec3 min{0, 0, 0};
  Vec3 max{0, 0, 0};
  bool empty = true;
};
Bounds bounds(const MeshSoup& soup);  // over referenced and unreferenced positions alike

// Checks the invariants every producer must keep (array sizes agree, indices in range).
// Returns the first violation as text, or an empty string.
std::string check_invariants(const MeshSoup& soup);

}  // namespace semanticmesh
