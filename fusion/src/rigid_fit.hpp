#pragma once
// The rigid motion that best maps one point set onto another (least squares; Kabsch),
// internal to fusion: how a bent component is seated on the edge it is made for.

#include <array>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion::detail {

struct RigidMotion {
  std::array<Vec3, 3> rows{Vec3{1, 0, 0}, Vec3{0, 1, 0}, Vec3{0, 0, 1}};  // the rotation
  Vec3 from_centroid{0, 0, 0}, to_centroid{0, 0, 0};

  Vec3 rotate(const Vec3& v) const;  // the rotation alone (directions)
  Vec3 apply(const Vec3& p) const;   // to_centroid + R (p - from_centroid)
};

// Minimises sum |R p_i + t - q_i|^2 over rotations R (no reflection) and translations t;
// `from` and `to` have the same size (at least 3 points not on one line for a unique R).
RigidMotion best_rigid_motion(const std::vector<Vec3>& from, const std::vector<Vec3>& to);

}  // namespace semanticmesh::fusion::detail
