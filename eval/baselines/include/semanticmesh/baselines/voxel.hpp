#pragma once
// The voxel baseline: level sets (Museth et al. 2002) with OpenVDB, the reference
// implementation. The building and each posed solid become narrow-band signed distance
// grids, combined as the Boolean does - building := (building - cut) ∪ closed
// (solid.hpp) - and the whole grid is meshed again after every edit, which is the honest
// per-edit cost of the approach (a user gets a mesh after each component).
// OpenVDB stays in voxel.cpp. Thread safety: one VoxelFuser per building (OpenVDB
// itself runs its steps on TBB threads).

#include <memory>
#include <string>
#include <vector>

#include "semanticmesh/baselines/result.hpp"
#include "semanticmesh/baselines/solid.hpp"
#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/placement.hpp"

namespace semanticmesh::baselines {

struct VoxelOptions {
  double voxel_size = 0.1;  // metres
  double half_width = 3.0;  // narrow band on each side of the surface, voxels
  double adaptivity = 0.0;  // volumeToMesh: 0 = uniform quads, up to 1 = fewer, larger faces
  SolidOptions solid;
};

class VoxelFuser {
 public:
  // Converts the building into a level set and meshes it once. The building must be
  // closed (a level set needs an inside): problem() says why not.
  VoxelFuser(const MeshSoup& building, std::vector<Component> library, VoxelOptions options = {});
  ~VoxelFuser();
  VoxelFuser(const VoxelFuser&) = delete;
  VoxelFuser& operator=(const VoxelFuser&) = delete;

  const std::string& problem() const;  // empty when the building became a level set
  double level_set_seconds() const;    // the building to a level set (constructor)
  double mesh_seconds() const;         // that level set to the first mesh (constructor)

  // Both solids to level sets, CSG into the building's grid, the whole grid meshed again.
  BaselineResult fuse(const Placement& placement, int instance);

  // The last mesh as triangles (OpenVDB's quads split). Faces whose centroid lies inside
  // a fused component's rim prism and within one voxel of its posed surface are in its
  // group; the rest are grouped wall / roof / ground by normal. Nothing else is carried
  // (no materials, no texture coordinates). Empty with a problem().
  MeshSoup mesh() const;
  size_t face_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::baselines
