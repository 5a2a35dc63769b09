#pragma once
// A posed component closed into a solid, and the prism that cuts the wall away inside
// its rim: what both baselines combine with the building (building - cut) ∪ closed, so
// that inside the rim the surface is the component's and outside it the building's.
// Thread safety: free functions over their arguments.

#include <cstddef>
#include <vector>

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/fusion/pose.hpp"

namespace semanticmesh::baselines {

struct SolidOptions {
  // The closing cap lies this far behind the component's deepest point (or the rim
  // plane when nothing is behind it), metres: a building is solid behind its walls.
  double back_margin = 0.3;
  // The cut prism reaches this far in front of the rim plane, metres: the façade inside
  // the rim goes even where it bulges (noisy façades bulge up to 0.5 m).
  double front_margin = 0.5;
  fusion::PoseLimits limits;  // as the fusion's min_scale / max_scale
};

struct PosedSolids {
  fusion::ComponentPose pose;
  // The posed component: its faces in its order, its groups; normals dropped.
  MeshSoup surface;
  // surface + walls along -normal from the rim + a planar back cap; closed, outward.
  // Its first surface.face_count() faces are the surface's.
  MeshSoup closed;
  // The prism over the rim from the back cap to front_margin in front of the rim plane;
  // closed, outward. Its walls behind the rim and its back cap are the very triangles
  // of `closed` (same doubles), so a Boolean glues the two exactly.
  MeshSoup cut;
  std::vector<Vec2> rim;        // the rim in the pose's (right, up) frame, metres, loop order
  double z_min = 0, z_max = 0;  // the posed component along the normal, from the rim plane
  double back = 0, front = 0;   // the back cap's and the front cap's distance from the rim plane
};

// Poses the component (fusion::pose_from_placement) and builds both solids. Problems: the
// pose's own, a library component without a single rim loop (NoSingleRim), a rim that is
// not a simple polygon (RimNotSimple), a component whose faces face into the wall
// (SolidNotAVolume).
fusion::Attempt<PosedSolids> posed_solids(const Component& component, const Placement& placement,
                                          const SolidOptions& options = {});

// The volume a closed, outward soup bounds (divergence theorem; negative when inward).
double enclosed_volume(const MeshSoup& soup);

}  // namespace semanticmesh::baselines
