#pragma once
// The exact mesh Boolean baseline (the paper's BSP-style peer, Campen & Kobbelt 2010):
// CGAL corefinement over the exact kernel (Epeck: exact predicates and exact
// constructions, so every intersection point is exact). Per component:
//   building := (building - cut prism over the rim) ∪ closed component   (solid.hpp)
// It needs a building that bounds a volume; photogrammetric meshes are open and noisy, so
// it fails where they are - and those failures are a result, counted, never hidden.
// CGAL stays in boolean.cpp. Thread safety: one BooleanFuser per building; different
// buildings run concurrently; close_holes is a free function.

#include <memory>
#include <string>
#include <vector>

#include "semanticmesh/baselines/result.hpp"
#include "semanticmesh/baselines/solid.hpp"
#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/placement.hpp"

namespace semanticmesh::baselines {

struct HoleFilling {
  MeshSoup soup;     // the input's faces in their order, then the new ones (no group)
  size_t holes = 0;  // border loops found
  size_t holes_filled = 0;
  size_t faces_added = 0;
};

// Fills every border loop with CGAL's hole filling (triangulate_hole: a 2D constrained
// Delaunay triangulation where the loop is nearly planar, else Liepa's minimal-weight
// triangulation); no vertex is added or moved. Error when the soup is not an oriented
// 2-manifold (repair_soup makes one); a loop that cannot be filled is a warning.
Result<HoleFilling> close_holes(const MeshSoup& building);

struct BooleanOptions {
  SolidOptions solid;
};

class BooleanFuser {
 public:
  // Copies the building into an exact halfedge mesh and checks that it bounds a volume
  // (closed, free of self-intersections, outward): problem() says why not.
  BooleanFuser(const MeshSoup& building, std::vector<Component> library,
               BooleanOptions options = {});
  ~BooleanFuser();
  BooleanFuser(const BooleanFuser&) = delete;
  BooleanFuser& operator=(const BooleanFuser&) = delete;

  // Empty when the building bounds a volume; else why not (then every fuse fails with it).
  const std::string& problem() const;
  double setup_seconds() const;  // the constructor: exact mesh and its checks

  // `placement` in the building's frame; the component's faces go into the group
  // "<class>_<instance>". A failed component leaves the building as it was.
  BaselineResult fuse(const Placement& placement, int instance);

  // The current result as triangles. Faces from the building keep its group and material,
  // with texture coordinates interpolated on the faces the Boolean split; faces of the
  // closed component are in its group; faces of the cut prism left standing (where the
  // façade stood in front of the rim) have no group (group_surfaces_by_normal names them).
  // With a problem(), the building as given.
  MeshSoup mesh() const;
  size_t face_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::baselines
