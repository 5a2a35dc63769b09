#pragma once
// The mesh every algorithm works on: CGAL::Surface_mesh over an exact-predicates /
// inexact-constructions kernel (doubles), with named properties for what photogrammetry
// carries per element:
//   "h:uv"       per corner (halfedge h = the corner of face(h) at target(h)): texture
//                coordinate, NaN when the corner has none;
//   "f:material" per face: index into materials(), kNone when none;
//   "f:group"    per face: index into groups() (semantic class + instance), kNone when none.
// Connectivity and attributes stay apart: algorithms that edit connectivity keep the
// properties with the elements through Surface_mesh itself.
// Include this only where the halfedge structure is needed; io works on MeshSoup.
// Thread safety: a Mesh is a value; concurrent reads are safe, writes need exclusion.

// CGAL's headers are on every include path (/usr/include), so without this a file could
// include them without CGAL's flags (-frounding-math) and no one would notice: the mesh
// library gives what links it SEMANTICMESH_CGAL_FLAGS with those flags.
#ifndef SEMANTICMESH_CGAL_FLAGS
#error "this file compiles CGAL: link semanticmesh::mesh, or name it in semanticmesh_cgal_units"
#endif

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <optional>
#include <vector>

#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/material.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/semantic.hpp"

namespace semanticmesh {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Vector3 = Kernel::Vector_3;
using SurfaceMesh = CGAL::Surface_mesh<Point3>;
using VertexIndex = SurfaceMesh::Vertex_index;
using HalfedgeIndex = SurfaceMesh::Halfedge_index;
using FaceIndex = SurfaceMesh::Face_index;

class Mesh {
 public:
  Mesh();
  Mesh(const Mesh& other);
  Mesh& operator=(const Mesh& other);
  Mesh(Mesh&& other) noexcept;
  Mesh& operator=(Mesh&& other) noexcept;

  SurfaceMesh& surface() { return sm_; }
  const SurfaceMesh& surface() const { return sm_; }

  using UvMap = SurfaceMesh::Property_map<HalfedgeIndex, Vec2>;
  using IndexMap = SurfaceMesh::Property_map<FaceIndex, int32_t>;
  UvMap uv() const { return uv_; }
  IndexMap material() const { return material_; }
  IndexMap group() const { return group_; }

  std::vector<Material>& materials() { return materials_; }
  const std::vector<Material>& materials() const { return materials_; }
  std::vector<SemanticGroup>& groups() { return groups_; }
  const std::vector<SemanticGroup>& groups() const { return groups_; }
  std::vector<std::string>& material_libraries() { return material_libraries_; }
  const std::vector<std::string>& material_libraries() const { return material_libraries_; }
  std::optional<LocalFrame>& frame() { return frame_; }
  const std::optional<LocalFrame>& frame() const { return frame_; }

  static bool has_uv(const Vec2& uv);  // false for the NaN "none" marker
  static Vec2 no_uv();

 private:
  void bind_properties();

  SurfaceMesh sm_;
  UvMap uv_;
  IndexMap material_;
  IndexMap group_;
  std::vector<Material> materials_;
  std::vector<SemanticGroup> groups_;
  std::vector<std::string> material_libraries_;
  std::optional<LocalFrame> frame_;
};

// Soup -> halfedge mesh. Fails (with the reason) when the soup is not a combinatorial
// 2-manifold with consistent orientation; repair_soup() makes one that is.
// Vertices keep their order (isolated ones included); faces keep their order.
Result<Mesh> build_mesh(const MeshSoup& soup);
// Halfedge mesh -> soup, faces in index order; texture coordinates are shared by value.
MeshSoup to_soup(const Mesh& mesh);

}  // namespace semanticmesh
