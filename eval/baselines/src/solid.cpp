#include "semanticmesh/baselines/solid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "baseline_try.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::baselines {
namespace {

// Ear clipping of a simple polygon (collinear runs allowed: such a vertex is never an
// ear, it goes once a neighbour's ear is cut). Triangles keep the polygon's own turning
// sense, so a cap stays consistent with the walls it closes. Empty when it gets stuck.
std::vector<Tri> triangulate_polygon(const std::vector<Vec2>& poly) {
  const int n = static_cast<int>(poly.size());
  double area2 = 0;
  for (int i = 0; i < n; ++i)
    area2 += poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1];
  const double sense = area2 > 0 ? 1.0 : -1.0;
  std::vector<int> left(n);
  for (int i = 0; i < n; ++i)
    left[i] = i;
  std::vector<Tri> out;
  while (left.size() > 3) {
    const int m = static_cast<int>(left.size());
    bool cut = false;
    for (int k = 0; k < m && !cut; ++k) {
      const int a = left[(k + m - 1) % m], b = left[k], c = left[(k + 1) % m];
      if (sense * orient2d(poly[a], poly[b], poly[c]) <= 0) continue;
      bool empty = true;
      for (int j : left) {
        if (j == a || j == b || j == c) continue;
        const Vec2& p = poly[j];
        if (sense * orient2d(poly[a], poly[b], p) >= 0 &&
            sense * orient2d(poly[b], poly[c], p) >= 0 &&
            sense * orient2d(poly[c], poly[a], p) >= 0) {
          empty = false;
          break;
        }
      }
      if (!empty) continue;
      out.push_back({a, b, c});
      left.erase(left.begin() + k);
      cut = true;
    }
    if (!cut) return {};
  }
  if (sense * orient2d(poly[left[0]], poly[left[1]], poly[left[2]]) <= 0) return {};
  out.push_back({left[0], left[1], left[2]});
  return out;
}

Vec3 at(const fusion::ComponentPose& pose, const Vec2& xy, double z) {
  Vec3 p = pose.centre;
  for (int i = 0; i < 3; ++i)
    p[i] += pose.right[i] * xy[0] + pose.up[i] * xy[1] + pose.normal[i] * z;
  return p;
}

}  // namespace

double enclosed_volume(const MeshSoup& soup) {
  double v = 0;
  for (const Tri& t : soup.triangles) {
    const Vec3& a = soup.positions[t[0]];
    v += dot(a, cross(soup.positions[t[1]], soup.positions[t[2]]));
  }
  return v / 6;
}

fusion::Attempt<PosedSolids> posed_solids(const Component& component, const Placement& placement,
                                          const SolidOptions& options) {
  using Solids = fusion::Attempt<PosedSolids>;
  using fusion::Failure;
  fusion::Attempt<fusion::ComponentPose> pose =
      fusion::pose_from_placement(placement, component.spec, options.limits);
  if (!pose) return fusion::Attempt<PosedSolids>::failed(pose.problem);
  const auto loops = border_loops(component.mesh);
  if (loops.size() != 1 || loops[0].size() < 3)
    return Solids::failed(Failure::NoSingleRim, "the library component has no single rim loop");
  const std::vector<int32_t>& rim = loops[0];
  const auto n = static_cast<int32_t>(rim.size());

  PosedSolids s;
  s.pose = *pose;
  s.surface = component.mesh;
  s.surface.normals.clear();
  for (Tri& t : s.surface.triangle_normals)
    t = {kNone, kNone, kNone};
  for (Vec3& p : s.surface.positions)
    p = s.pose.apply(p);
  bool first = true;
  for (const Tri& t : component.mesh.triangles) {
    for (int32_t v : t) {
      const double z = component.mesh.positions[v][2] * s.pose.kz;
      s.z_min = first ? z : std::min(s.z_min, z);
      s.z_max = first ? z : std::max(s.z_max, z);
      first = false;
    }
  }
  for (int32_t v : rim) {
    const Vec3& q = component.mesh.positions[v];
    s.rim.push_back({q[0] * s.pose.kx, q[1] * s.pose.ky});
  }
  s.back = std::max(0.0, -s.z_min) + options.back_margin;
  s.front = options.front_margin;
  const std::vector<Tri> cap = triangulate_polygon(s.rim);
  if (cap.empty())
    return Solids::failed(Failure::RimNotSimple, "the component's rim is not a simple polygon");

  // closed: the surface, then the back loop. A border loop runs against its faces, so a
  // wall over rim edge a -> b runs a -> b too; the cap keeps the loop's own sense.
  s.closed.positions = s.surface.positions;
  s.closed.triangles = s.surface.triangles;
  s.closed.triangle_texcoords.assign(s.closed.triangles.size(), {kNone, kNone, kNone});
  s.closed.triangle_normals.assign(s.closed.triangles.size(), {kNone, kNone, kNone});
  s.closed.face_material.assign(s.closed.triangles.size(), kNone);
  s.closed.face_group.assign(s.closed.triangles.size(), kNone);
  std::vector<Vec3> back_loop;
  for (const Vec2& xy : s.rim)
    back_loop.push_back(at(s.pose, xy, -s.back));
  const auto back0 = static_cast<int32_t>(s.closed.positions.size());
  s.closed.positions.insert(s.closed.positions.end(), back_loop.begin(), back_loop.end());
  for (int32_t i = 0; i < n; ++i) {
    const int32_t j = (i + 1) % n;
    s.closed.add_triangle({rim[i], rim[j], back0 + j});
    s.closed.add_triangle({rim[i], back0 + j, back0 + i});
  }
  for (const Tri& t : cap)
    s.closed.add_triangle({back0 + t[0], back0 + t[1], back0 + t[2]});

  // cut: rim loop, back loop, front loop; the walls behind the rim and the back cap as in
  // `closed`, then the walls in front (sharing the rim edges, so they run b -> a) and the
  // front cap, reversed.
  for (int32_t v : rim)
    s.cut.positions.push_back(s.surface.positions[v]);
  s.cut.positions.insert(s.cut.positions.end(), back_loop.begin(), back_loop.end());
  for (const Vec2& xy : s.rim)
    s.cut.positions.push_back(at(s.pose, xy, s.front));
  const int32_t b0 = n, f0 = 2 * n;
  for (int32_t i = 0; i < n; ++i) {
    const int32_t j = (i + 1) % n;
    s.cut.add_triangle({i, j, b0 + j});
    s.cut.add_triangle({i, b0 + j, b0 + i});
  }
  for (const Tri& t : cap)
    s.cut.add_triangle({b0 + t[0], b0 + t[1], b0 + t[2]});
  for (int32_t i = 0; i < n; ++i) {
    const int32_t j = (i + 1) % n;
    s.cut.add_triangle({j, i, f0 + i});
    s.cut.add_triangle({j, f0 + i, f0 + j});
  }
  for (const Tri& t : cap)
    s.cut.add_triangle({f0 + t[2], f0 + t[1], f0 + t[0]});

  if (!(enclosed_volume(s.closed) > 0) || !(enclosed_volume(s.cut) > 0)) {
    return Solids::failed(
        Failure::SolidNotAVolume,
        "the closed component has no positive volume (its faces face into the wall?)");
  }
  return {std::move(s), {}};
}

BaselineTry::BaselineTry(const Placement& placement, size_t faces) : start_(Clock::now()) {
  r_.id = placement.id;
  r_.component = placement.component;
  r_.faces_before = r_.faces_after = faces;
}

BaselineResult BaselineTry::fail(fusion::Problem why) {
  r_.set(BaselineResult::Status::Failed, std::move(why));
  r_.seconds = seconds_since(start_);
  return r_;
}

void BaselineTry::fused(size_t faces) {
  r_.status = BaselineResult::Status::Fused;
  r_.faces_after = faces;
  r_.seconds = seconds_since(start_);
}

fusion::Attempt<PosedSolids> solids_for(const fusion::Problem& setup,
                                        const std::map<std::string, Component>& library,
                                        const Placement& placement, const SolidOptions& options,
                                        const Component*& component) {
  if (setup) return fusion::Attempt<PosedSolids>::failed(setup);
  const auto it = library.find(placement.component);
  if (it == library.end())
    return fusion::Attempt<PosedSolids>::failed(fusion::unknown_component(placement.component));
  component = &it->second;
  return posed_solids(it->second, placement, options);
}

}  // namespace semanticmesh::baselines
