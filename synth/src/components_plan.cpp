#include "components_plan.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "random.hpp"
#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::synth::detail {
namespace {

constexpr double kBay = 3.0;
constexpr double kWallMargin = 1.0;

std::string instance_id(const std::string& building, SemanticClass c, int instance) {
  return building + "-" + group_name(c, instance);
}

// A detector's pose: a couple of centimetres and about a degree and a half off.
void add_pose_noise(Placement& p, Rng& rng) {
  for (double& c : p.centre)
    c += 0.02 * rng.normal();
  Vec3 n = p.normal;
  for (double& c : n)
    c += 0.025 * rng.normal();
  p.normal = unit_by_division(n);
  const double d = p.up[0] * p.normal[0] + p.up[1] * p.normal[1] + p.up[2] * p.normal[2];
  p.up = unit_by_division(
      {p.up[0] - d * p.normal[0], p.up[1] - d * p.normal[1], p.up[2] - d * p.normal[2]});
}

// Rodrigues: v turned by `angle` about the unit `axis`.
Vec3 rotated(const Vec3& v, const Vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double k = (axis[0] * v[0] + axis[1] * v[1] + axis[2] * v[2]) * (1 - c);
  const Vec3 x = cross(axis, v);
  return {v[0] * c + x[0] * s + axis[0] * k, v[1] * c + x[1] * s + axis[1] * k,
          v[2] * c + x[2] * s + axis[2] * k};
}

// What a detector on a photogrammetric mesh delivers (a box fitted to a blurred dent):
// the centre up to 5 cm off along each axis of the component's frame, the frame turned
// by up to 3 degrees about a random axis, width and height each up to 10 % off. Uniform
// within those bounds, so tests can hold the bounds exactly.
void add_detection_error(Placement& p, Rng& rng) {
  const Vec3 n = p.normal, u = p.up, r = cross(u, n);
  const double dr = rng.uniform(-0.05, 0.05), du = rng.uniform(-0.05, 0.05);
  const double dn = rng.uniform(-0.05, 0.05);
  for (int k = 0; k < 3; ++k)
    p.centre[k] += dr * r[k] + du * u[k] + dn * n[k];
  const double z = rng.uniform(-1, 1), phi = rng.uniform(0, 6.283185307179586);
  const double xy = std::sqrt(1 - z * z);
  const Vec3 axis{xy * std::cos(phi), xy * std::sin(phi), z};
  const double angle = rng.uniform(0, 3.0) * std::numbers::pi / 180;
  p.normal = unit_by_division(rotated(n, axis, angle));
  p.up = unit_by_division(rotated(u, axis, angle));
  p.width *= rng.uniform(0.9, 1.1);
  p.height *= rng.uniform(0.9, 1.1);
}

void add_bad_placements(const BuildingPlan& plan, std::vector<PlannedComponent>& comps,
                        double fraction) {
  const size_t valid = comps.size();
  const auto count = static_cast<size_t>(std::llround(fraction * static_cast<double>(valid)));
  for (size_t k = 0; k < count && valid > 0; ++k) {
    const PlannedComponent& base = comps[(k * 7919 + 13) % valid];
    PlannedComponent bad = base;
    bad.valid = false;
    char id[32];
    std::snprintf(id, sizeof id, "-bad_%04zu", k + 1);
    Placement& p = bad.written;
    p.id = plan.id + id;
    p.expect = "reject";
    const Vec3 n = base.exact.normal;
    switch (k % 5) {
      case 0:
        for (int i = 0; i < 3; ++i)
          p.centre[i] = base.exact.centre[i] + 6.0 * n[i];
        p.reason = "off any facade: 6 m in front of the wall";
        break;
      case 1: {
        const Vec3 right{n[1], -n[0], 0};  // up x normal with up = z
        for (int i = 0; i < 3; ++i)
          p.centre[i] = base.exact.centre[i] + 0.4 * base.exact.width * right[i];
        p.reason = "overlaps placement " + base.written.id;
        break;
      }
      case 2: {
        // Centred on the top of its wall: the eaves, or on a gable end the roof line
        // rising to the ridge there (a window at eave height on a gable is just a window).
        p.centre = base.exact.centre;
        p.centre[2] = plan.eave_z;
        const bool gable_end = plan.roof == Roof::Gable && base.ring == 0 &&
                               (plan.gable_along_x ? base.wall % 2 == 1 : base.wall % 2 == 0);
        if (gable_end) {
          const double half = plan.rings[0][base.wall].length / 2;
          p.centre[2] += plan.ridge_rise * (1 - std::abs(base.s - half) / half);
        }
        p.reason = "crosses the roof edge";
        break;
      }
      case 3:
        p.width = 40.0;
        p.reason = "absurd size: 40 m wide";
        break;
      default:
        p.width = 0.02;
        p.height = 0.02;
        p.reason = "absurd size: 2 cm";
        break;
    }
    comps.push_back(std::move(bad));
  }
}

}  // namespace

StandardSize standard_size(SemanticClass c) {
  switch (c) {
    case SemanticClass::Door:
      return {1.1, 2.2};
    case SemanticClass::BuildingInstallation:
      return {2.4, 1.2};
    default:
      return {1.2, 1.4};
  }
}

std::vector<PlannedComponent> plan_components(const BuildingPlan& plan, uint64_t seed,
                                              double bad_fraction) {
  Rng rng = Rng::stream(seed, static_cast<uint64_t>(plan.index), 2);
  const double scale = rng.uniform(0.9, 1.1);  // one window size per building
  std::vector<PlannedComponent> comps;
  int counts[kSemanticClassCount] = {};
  for (size_t r = 0; r < plan.rings.size(); ++r) {
    for (size_t w = 0; w < plan.rings[r].size(); ++w) {
      const WallCurve& wall = plan.rings[r][w];
      const int bays = static_cast<int>((wall.length - 2 * kWallMargin) / kBay);
      if (bays < 1) continue;
      const bool front = r == 0 && w == 0;  // the door wall
      for (int f = 0; f < plan.floors; ++f) {
        const double floor_z = plan.ground_z + f * kFloorHeight;
        for (int b = 0; b < bays; ++b) {
          SemanticClass c = SemanticClass::Window;
          if (front && f == 0 && b == bays / 2) c = SemanticClass::Door;
          if (front && f >= 1 && plan.balconies && b % 2 == 0)
            c = SemanticClass::BuildingInstallation;
          const StandardSize size = standard_size(c);
          const double k = c == SemanticClass::Window ? scale : 1.0;
          PlannedComponent pc;
          pc.semantic = c;
          pc.instance = ++counts[static_cast<int>(c)];
          pc.ring = static_cast<int>(r);
          pc.wall = static_cast<int>(w);
          pc.s = kWallMargin + (b + 0.5) * (wall.length - 2 * kWallMargin) / bays;
          pc.z = c == SemanticClass::Door                   ? floor_z + 0.05 + size.height / 2
                 : c == SemanticClass::BuildingInstallation ? floor_z + size.height / 2
                                                            : floor_z + 1.65;
          const Point2 at = wall.point(pc.s);
          const Point2 out = wall.outward(pc.s);
          Placement& p = pc.exact;
          p.id = instance_id(plan.id, c, pc.instance);
          p.building = plan.id;
          p.component = std::string(short_name(c));
          p.centre = {at[0], at[1], pc.z};
          p.normal = {out[0], out[1], 0.0};
          p.up = {0.0, 0.0, 1.0};
          p.width = size.width * k;
          p.height = size.height * k;
          p.expect = "fuse";
          pc.written = p;
          if (plan.facade == FacadeKind::Photogrammetric)
            add_detection_error(pc.written, rng);
          else
            add_pose_noise(pc.written, rng);
          comps.push_back(std::move(pc));
        }
      }
    }
  }
  add_bad_placements(plan, comps, bad_fraction);
  return comps;
}

}  // namespace semanticmesh::synth::detail
