#pragma once
// Laplacian deformation of a component with rotation invariance (method.md step 6, the
// paper's section 3.3.2, eqs. 6-7): the rim is pinned to its embedded position on the
// façade, the interior follows so that each vertex keeps its Laplacian coordinate rotated
// by its local frame rotation - applied edge by edge (each edge of δ turned by the mean of
// its two end frames), which equals R·δ when the frames agree and keeps flat parts from
// sinking where they do not. Frames come from the rim ("surface" frames, interpolated to
// the interior as in Lipman et al. 2005) or are the component's own rigid frame
// ("component" frames, the paper's fix for noisy façades). Sparse Cholesky (Eigen).
// Thread safety: free functions over their arguments.

#include <array>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion {

using Mat3 = std::array<double, 9>;  // row-major rotation

struct DeformInput {
  std::vector<Vec3> rest;  // the component rigidly posed (T·Q̂), local ids
  std::vector<Tri> triangles;
  std::vector<int32_t> rim;      // the rim's vertex ids, in loop order
  std::vector<Vec3> rim_target;  // where each rim vertex must go (the embedded ∂Q̃)
  // Surface frames: the rotation at each rim vertex (from the component's rest frame to
  // the façade's local frame there). Empty: component frames (one rigid rotation, the
  // best fit of the rim's rest positions to its targets).
  std::vector<Mat3> rim_rotation;
};

struct DeformResult {
  std::vector<Vec3> positions;  // rim vertices exactly at rim_target
  double max_rotation_deg = 0;  // largest interpolated frame rotation, for the report
};

Result<DeformResult> deform_component(const DeformInput& input);

// The rotation taking unit vector a to unit vector b about their common normal (minimal
// rotation; identity when equal, a half turn about any normal axis when opposite).
Mat3 minimal_rotation(const Vec3& a, const Vec3& b);

}  // namespace semanticmesh::fusion
