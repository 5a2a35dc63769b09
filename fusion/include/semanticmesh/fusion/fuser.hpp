#pragma once
// Fusion of components into one building's mesh (method.md steps 1-8), one after another
// (the editing tree, eq. 1): S_i = (S_{i-1} \ U_i) ∪ V_i. Each placement ends with a
// status, the kind of failure and a reason (outcome.hpp); a component that cannot be
// fused leaves the mesh as it was.
// The Fuser keeps what is reused across the components of one building (a search tree
// over the faces); every step after the seed search is local to the patch.
// Thread safety: one Fuser per building mesh; different buildings fuse concurrently.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/fusion/fuse_options.hpp"
#include "semanticmesh/mesh/mesh.hpp"

namespace semanticmesh::fusion {

class Fuser {
 public:
  // `mesh` must outlive the Fuser; it is edited in place. `library` is looked up by name.
  Fuser(Mesh& mesh, std::vector<Component> library, FuseOptions options = {});
  ~Fuser();
  Fuser(const Fuser&) = delete;
  Fuser& operator=(const Fuser&) = delete;

  // `placement` in the mesh's local frame (centre relative to the frame origin).
  // `instance` numbers the component's group: "<class>_<instance>".
  ComponentResult fuse(const Placement& placement, int instance);

  // Distance from a point (mesh frame) to the surface as it is now; infinity when no
  // surface is within `reach` metres.
  double distance_to_surface(const Vec3& point, double reach = 10.0);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::fusion
