#include "semanticmesh/fusion/pose.hpp"

#include <cmath>
#include <string>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion {
namespace {

// Division by the norm (not multiplication by its inverse): the poses must stay
// bit-identical to the ones fusion computed before this function existed.
Vec3 unit(const Vec3& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}
bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

Result<ComponentPose> pose_from_placement(const Placement& pl, const ComponentSpec& spec,
                                          const PoseLimits& limits) {
  if (!finite(pl.centre) || !finite(pl.normal) || !finite(pl.up) || !std::isfinite(pl.width) ||
      !std::isfinite(pl.height))
    return make_error<ComponentPose>("", 0, "the pose has a non-finite number");
  if (norm(pl.normal) < 1e-9 || norm(pl.up) < 1e-9)
    return make_error<ComponentPose>("", 0, "the normal or up vector is zero");
  ComponentPose pose;
  pose.centre = pl.centre;
  pose.normal = unit(pl.normal);
  const Vec3 up_raw = sub(
      pl.up, {pose.normal[0] * dot(pl.up, pose.normal), pose.normal[1] * dot(pl.up, pose.normal),
              pose.normal[2] * dot(pl.up, pose.normal)});
  if (norm(up_raw) < 1e-6)
    return make_error<ComponentPose>("", 0, "the up vector is parallel to the normal");
  pose.up = unit(up_raw);
  pose.right = cross(pose.up, pose.normal);
  pose.kx = pl.width / spec.width;
  pose.ky = pl.height / spec.height;
  pose.kz = pl.depth ? *pl.depth / spec.depth : 1.0;
  for (double k : {pose.kx, pose.ky, pose.kz}) {
    if (!(k >= limits.min_scale && k <= limits.max_scale)) {
      return make_error<ComponentPose>("", 0,
                                       "absurd size: " + std::to_string(pl.width) + " x " +
                                           std::to_string(pl.height) + " m for a " + spec.name +
                                           " of " + std::to_string(spec.width) + " x " +
                                           std::to_string(spec.height) + " m");
    }
  }
  Result<ComponentPose> r;
  r.value = pose;
  return r;
}

}  // namespace semanticmesh::fusion
