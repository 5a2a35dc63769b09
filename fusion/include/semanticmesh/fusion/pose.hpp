#pragma once
// Method step 1: a library component posed by a placement. Shared by the fusion and the
// baselines (baselines/), so every method puts a component at the very same place.
// Thread safety: plain values and a free function.

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/core/vec.hpp"
#include "semanticmesh/fusion/outcome.hpp"

namespace semanticmesh::fusion {

// The component rigidly posed and scaled per axis: component x (width) runs along
// right = up x normal, y along up, z along the outward normal.
struct ComponentPose {
  Vec3 centre{0, 0, 0}, right{1, 0, 0}, up{0, 0, 1}, normal{0, -1, 0};
  double kx = 1, ky = 1, kz = 1;  // placement size / library size (kz = 1 without a depth)

  // A point of the component frame in the mesh frame.
  Vec3 apply(const Vec3& q) const {
    Vec3 p = centre;
    for (int i = 0; i < 3; ++i)
      p[i] += right[i] * q[0] * kx + up[i] * q[1] * ky + normal[i] * q[2] * kz;
    return p;
  }
};

// Placement size / library size outside [min_scale, max_scale] is an absurd size.
struct PoseLimits {
  double min_scale = 0.25, max_scale = 4.0;
};

// The pose, or the problem that left none: BadPose (a non-finite number, a zero normal or
// up vector, up parallel to the normal) or AbsurdSize.
Attempt<ComponentPose> pose_from_placement(const Placement& placement, const ComponentSpec& spec,
                                           const PoseLimits& limits = {});

}  // namespace semanticmesh::fusion
