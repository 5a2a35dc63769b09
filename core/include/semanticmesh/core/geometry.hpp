#pragma once
// Small exact-enough geometry on plain vectors, shared by every module.

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh {

// The point of triangle abc closest to p (Ericson, Real-Time Collision Detection, 5.1.5).
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);
double distance(const Vec3& a, const Vec3& b);

}  // namespace semanticmesh
