#pragma once
// All the placements of one building, fused one after another into its mesh (the
// editing tree), as `semanticmesh fuse` and the district pipeline run it.

#include <string>
#include <vector>

#include "semanticmesh/fusion/fuser.hpp"

namespace semanticmesh::fusion {

struct BuildingFuseOptions {
  FuseOptions fuse;
  std::string building;       // use the placements with this building id; empty: by location
  double max_distance = 2.0;  // without `building`: placements this close to the mesh are used
};

struct BuildingFuseResult {
  std::vector<ComponentResult> components;  // in placement order
  std::vector<size_t> placement;            // index into the placements given, per result
  size_t library_faces_fused = 0;           // f(Q) summed over fused components (for γ)
};

// `placements` in the mesh's local frame. Instances are numbered per class in placement
// order (window_0001, window_0002, ...), counting every placement tried, so the numbers
// do not depend on which ones fail.
BuildingFuseResult fuse_building(Mesh& mesh, const std::vector<Placement>& placements,
                                 const std::vector<Component>& library,
                                 const BuildingFuseOptions& options = {});

// Faces without a group get the surface class their normal says: roof (n_z > 0.5),
// ground (n_z < -0.5) or wall, as every output of the project groups the original.
void group_surfaces_by_normal(MeshSoup& soup);

}  // namespace semanticmesh::fusion
