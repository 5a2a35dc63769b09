#include "semanticmesh/fusion/pose.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion {
namespace {

// Three significant digits: sizes read as a person writes them (1.45, 40, 0.02).
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

bool finite(const Vec3& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}

}  // namespace

Attempt<ComponentPose> pose_from_placement(const Placement& pl, const ComponentSpec& spec,
                                           const PoseLimits& limits) {
  using Posed = Attempt<ComponentPose>;
  if (!finite(pl.centre) || !finite(pl.normal) || !finite(pl.up) || !std::isfinite(pl.width) ||
      !std::isfinite(pl.height))
    return Posed::failed(Failure::BadPose, "the pose has a non-finite number");
  if (norm(pl.normal) < 1e-9 || norm(pl.up) < 1e-9)
    return Posed::failed(Failure::BadPose, "the normal or up vector is zero");
  ComponentPose pose;
  pose.centre = pl.centre;
  pose.normal = unit_by_division(pl.normal);
  const Vec3 up_raw = sub(
      pl.up, {pose.normal[0] * dot(pl.up, pose.normal), pose.normal[1] * dot(pl.up, pose.normal),
              pose.normal[2] * dot(pl.up, pose.normal)});
  if (norm(up_raw) < 1e-6)
    return Posed::failed(Failure::BadPose, "the up vector is parallel to the normal");
  pose.up = unit_by_division(up_raw);
  pose.right = cross(pose.up, pose.normal);
  pose.kx = pl.width / spec.width;
  pose.ky = pl.height / spec.height;
  pose.kz = pl.depth ? *pl.depth / spec.depth : 1.0;
  const char* axes[3] = {"width", "height", "depth"};
  const double scales[3] = {pose.kx, pose.ky, pose.kz};
  for (int a = 0; a < 3; ++a) {
    if (!(scales[a] >= limits.min_scale && scales[a] <= limits.max_scale)) {
      const double placed[3] = {pl.width, pl.height, pl.depth.value_or(spec.depth)};
      const double library[3] = {spec.width, spec.height, spec.depth};
      std::string m = "absurd size: ";
      m += axes[a];
      m += " " + short_number(placed[a]) + " m for a " + spec.name + " of " +
           short_number(library[a]) + " m (a placement may be " + short_number(limits.min_scale) +
           " to " + short_number(limits.max_scale) + " times the library's size)";
      return Posed::failed(Failure::AbsurdSize, std::move(m));
    }
  }
  return {pose, {}};
}

}  // namespace semanticmesh::fusion
