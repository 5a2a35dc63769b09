#include "semanticmesh/mesh/geometry_checks.hpp"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <algorithm>

#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/mesh/repair.hpp"

namespace semanticmesh {

SelfIntersectionReport find_self_intersections(const MeshSoup& soup) {
  // CGAL tests self-intersections on a halfedge mesh. A manifold copy is made without
  // moving any point; duplicate faces are kept, since they do overlap.
  MeshSoup copy;
  copy.positions = soup.positions;
  copy.triangles = soup.triangles;
  copy.triangle_texcoords.assign(soup.triangles.size(), {kNone, kNone, kNone});
  copy.triangle_normals = copy.triangle_texcoords;
  copy.face_material.assign(soup.triangles.size(), kNone);
  copy.face_group = copy.face_material;
  RepairOptions options;
  options.remove_duplicate_faces = false;
  const RepairReport repair = repair_soup(copy, options);

  SelfIntersectionReport report;
  Result<Mesh> mesh = build_mesh(copy);
  if (!mesh) return report;  // cannot happen after repair_soup; nothing to report then
  const SurfaceMesh& sm = mesh->surface();
  std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(sm, std::back_inserter(pairs));

  std::vector<int32_t> faces;
  for (const auto& [a, b] : pairs) {
    int32_t fa = repair.face_origin[a.idx()];
    int32_t fb = repair.face_origin[b.idx()];
    if (fa > fb) std::swap(fa, fb);
    report.face_pairs.emplace_back(fa, fb);
    faces.push_back(fa);
    faces.push_back(fb);
  }
  std::sort(report.face_pairs.begin(), report.face_pairs.end());
  std::sort(faces.begin(), faces.end());
  report.faces_involved =
      static_cast<size_t>(std::unique(faces.begin(), faces.end()) - faces.begin());
  return report;
}

size_t count_zero_area_faces(const MeshSoup& soup) {
  size_t count = 0;
  for (const Tri& t : soup.triangles) {
    const auto& a = soup.positions[t[0]];
    const auto& b = soup.positions[t[1]];
    const auto& c = soup.positions[t[2]];
    if (CGAL::collinear(Point3(a[0], a[1], a[2]), Point3(b[0], b[1], b[2]),
                        Point3(c[0], c[1], c[2])))
      ++count;
  }
  return count;
}

}  // namespace semanticmesh
