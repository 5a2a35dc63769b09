#include "semanticmesh/fusion/fuse_building.hpp"

#include <cmath>
#include <map>

namespace semanticmesh::fusion {

BuildingFuseResult fuse_building(Mesh& mesh, const std::vector<Placement>& placements,
                                 const std::vector<Component>& library,
                                 const BuildingFuseOptions& options) {
  BuildingFuseResult out;
  std::map<std::string, SemanticClass> class_of;
  std::map<std::string, size_t> faces_of;
  for (const Component& c : library) {
    class_of[c.spec.name] = c.spec.semantic;
    faces_of[c.spec.name] = c.mesh.face_count();
  }
  Fuser fuser(mesh, library, options.fuse);
  int instances[kSemanticClassCount] = {};
  for (size_t i = 0; i < placements.size(); ++i) {
    const Placement& p = placements[i];
    if (!options.building.empty()) {
      if (p.building != options.building) continue;
    } else if (!(fuser.distance_to_surface(p.centre, options.max_distance) <=
                 options.max_distance)) {
      continue;  // another building's
    }
    const auto it = class_of.find(p.component);
    const SemanticClass c = it == class_of.end() ? SemanticClass::Unclassified : it->second;
    out.components.push_back(fuser.fuse(p, ++instances[static_cast<int>(c)]));
    out.placement.push_back(i);
    if (out.components.back().status == ComponentResult::Status::Fused)
      out.library_faces_fused += faces_of[p.component];
  }
  return out;
}

void group_surfaces_by_normal(MeshSoup& soup) {
  int32_t groups[3] = {kNone, kNone, kNone};
  const SemanticClass classes[3] = {SemanticClass::WallSurface, SemanticClass::RoofSurface,
                                    SemanticClass::GroundSurface};
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    if (soup.face_group[f] != kNone) continue;
    const Tri& t = soup.triangles[f];
    const Vec3 &a = soup.positions[t[0]], &b = soup.positions[t[1]], &c = soup.positions[t[2]];
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::hypot(n[0], n[1], n[2]);
    const double nz = len > 0 ? n[2] / len : 0;
    const int k = nz > 0.5 ? 1 : nz < -0.5 ? 2 : 0;
    if (groups[k] == kNone) groups[k] = soup.group_index(group_name(classes[k]));
    soup.face_group[f] = groups[k];
  }
}

}  // namespace semanticmesh::fusion
