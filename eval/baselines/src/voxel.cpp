// The one file that compiles OpenVDB.
#include "semanticmesh/baselines/voxel.hpp"

#include <openvdb/openvdb.h>
#include <openvdb/tools/Composite.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <mutex>

#include "baseline_try.hpp"
#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/semantic.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"

namespace semanticmesh::baselines {
namespace {

using fusion::Failure;

struct VdbMesh {
  std::vector<openvdb::Vec3s> points;
  std::vector<openvdb::Vec3I> triangles;
};

VdbMesh to_vdb(const MeshSoup& soup) {
  VdbMesh m;
  m.points.reserve(soup.positions.size());
  for (const Vec3& p : soup.positions)
    m.points.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]),
                          static_cast<float>(p[2]));
  m.triangles.reserve(soup.triangles.size());
  for (const Tri& t : soup.triangles)
    m.triangles.emplace_back(t[0], t[1], t[2]);
  return m;
}

// A fused component, kept to tell its faces apart in the meshed grid.
struct Fused {
  std::string group;
  fusion::ComponentPose pose;
  std::vector<Vec2> rim;
  Vec2 lo{0, 0}, hi{0, 0};  // the rim's bounding box in the pose's (right, up) frame
  double z_min = 0, z_max = 0;
  std::vector<std::array<Vec3, 3>> triangles;  // the posed surface
};

}  // namespace

struct VoxelFuser::Impl {
  std::map<std::string, Component> library;
  VoxelOptions options;
  openvdb::math::Transform::Ptr transform;
  openvdb::FloatGrid::Ptr grid;
  VdbMesh last;  // the last mesh, triangles only
  std::vector<Fused> fused;
  fusion::Problem problem;  // the building's: then every fuse fails with it
  double level_set_seconds = 0, mesh_seconds = 0;

  openvdb::FloatGrid::Ptr level_set(const MeshSoup& soup) const {
    const VdbMesh m = to_vdb(soup);
    return openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
        *transform, m.points, m.triangles, static_cast<float>(options.half_width));
  }
  void remesh() {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(*grid, points, triangles, quads, 0.0, options.adaptivity);
    // OpenVDB's polygons turn clockwise seen from outside: reversed, they face out.
    last.points = std::move(points);
    last.triangles.clear();
    last.triangles.reserve(triangles.size() + 2 * quads.size());
    for (const openvdb::Vec3I& t : triangles)
      last.triangles.emplace_back(t[2], t[1], t[0]);
    for (const openvdb::Vec4I& q : quads) {
      last.triangles.emplace_back(q[2], q[1], q[0]);
      last.triangles.emplace_back(q[3], q[2], q[0]);
    }
  }
  BaselineResult fuse(const Placement& pl, int instance);
  MeshSoup to_soup() const;
};

VoxelFuser::VoxelFuser(const MeshSoup& building, std::vector<Component> library,
                       VoxelOptions options)
    : impl_(std::make_unique<Impl>()) {
  static std::once_flag initialized;
  std::call_once(initialized, [] { openvdb::initialize(); });
  Impl& m = *impl_;
  m.options = options;
  for (Component& c : library) {
    const std::string name = c.spec.name;
    m.library.emplace(name, std::move(c));
  }
  if (!(options.voxel_size > 0) || !std::isfinite(options.voxel_size) ||
      !(options.half_width >= 1)) {
    m.problem = {Failure::BadOptions, "bad voxel options: voxel size " +
                                          std::to_string(options.voxel_size) + " m, half width " +
                                          std::to_string(options.half_width) + " voxels"};
    return;
  }
  // A level set needs an inside: an open building would leak its sign through the holes.
  const TopologyReport t = analyze_topology(building);
  bool finite = true;
  for (const Tri& tri : building.triangles) {
    for (int32_t v : tri) {
      const Vec3& p = building.positions[v];
      finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    }
  }
  if (building.triangles.empty()) {
    m.problem = {Failure::BuildingNotAVolume,
                 "the building does not bound a volume: it has no faces"};
  } else if (!finite) {
    m.problem = {Failure::BuildingNotAVolume, "the building has a non-finite coordinate"};
  } else if (t.border_edges > 0) {
    m.problem = {Failure::BuildingNotAVolume,
                 "the building does not bound a volume: it is open (" +
                     std::to_string(t.border_edges) + " border edges in " +
                     std::to_string(t.border_loops) + " loops; close_holes fills them)"};
  }
  if (m.problem) return;
  try {
    m.transform = openvdb::math::Transform::createLinearTransform(options.voxel_size);
    auto start = Clock::now();
    m.grid = m.level_set(building);
    m.level_set_seconds = seconds_since(start);
    start = Clock::now();
    m.remesh();
    m.mesh_seconds = seconds_since(start);
  } catch (const std::exception& e) {
    m.problem = {Failure::BaselineThrew,
                 "the building could not be made a level set: " + std::string(e.what())};
    m.grid.reset();
  }
}

VoxelFuser::~VoxelFuser() = default;

const std::string& VoxelFuser::problem() const {
  return impl_->problem.message;
}
double VoxelFuser::level_set_seconds() const {
  return impl_->level_set_seconds;
}
double VoxelFuser::mesh_seconds() const {
  return impl_->mesh_seconds;
}
size_t VoxelFuser::face_count() const {
  return impl_->last.triangles.size();
}
BaselineResult VoxelFuser::fuse(const Placement& placement, int instance) {
  return impl_->fuse(placement, instance);
}
MeshSoup VoxelFuser::mesh() const {
  return impl_->to_soup();
}

BaselineResult VoxelFuser::Impl::fuse(const Placement& pl, int instance) {
  BaselineTry attempt(pl, last.triangles.size());
  BaselineResult& r = attempt.result();
  const Component* component = nullptr;
  fusion::Attempt<PosedSolids> solids = solids_for(problem, library, pl, options.solid, component);
  if (!solids) return attempt.fail(solids.problem);
  try {
    // In place, no copy of the building's grid: what can throw (the conversions, CSG's
    // check of the background values) throws before the grid is touched.
    openvdb::FloatGrid::Ptr cut = level_set(solids->cut);
    openvdb::FloatGrid::Ptr closed = level_set(solids->closed);
    openvdb::tools::csgDifference(*grid, *cut);
    openvdb::tools::csgUnion(*grid, *closed);
    remesh();
  } catch (const std::exception& e) {
    return attempt.fail({Failure::BaselineThrew, "OpenVDB threw: " + std::string(e.what())});
  }

  Fused f;
  f.group = group_name(component->spec.semantic, instance);
  f.pose = solids->pose;
  f.rim = solids->rim;
  f.lo = f.hi = f.rim.front();
  for (const Vec2& p : f.rim) {
    f.lo = {std::min(f.lo[0], p[0]), std::min(f.lo[1], p[1])};
    f.hi = {std::max(f.hi[0], p[0]), std::max(f.hi[1], p[1])};
  }
  f.z_min = solids->z_min;
  f.z_max = solids->z_max;
  for (const Tri& t : solids->surface.triangles) {
    f.triangles.push_back({solids->surface.positions[t[0]], solids->surface.positions[t[1]],
                           solids->surface.positions[t[2]]});
  }
  fused.push_back(std::move(f));
  r.group = fused.back().group;
  attempt.fused(last.triangles.size());
  return r;
}

MeshSoup VoxelFuser::Impl::to_soup() const {
  MeshSoup out;
  out.positions.reserve(last.points.size());
  for (const openvdb::Vec3s& p : last.points)
    out.positions.push_back({p[0], p[1], p[2]});
  std::vector<int32_t> group_of_fused;
  for (const Fused& f : fused)
    group_of_fused.push_back(out.group_index(f.group));
  const double h = options.voxel_size;
  for (const openvdb::Vec3I& t : last.triangles) {
    const Tri tri{static_cast<int32_t>(t[0]), static_cast<int32_t>(t[1]),
                  static_cast<int32_t>(t[2])};
    const Vec3 c = scale(
        add(add(out.positions[tri[0]], out.positions[tri[1]]), out.positions[tri[2]]), 1.0 / 3);
    int32_t group = kNone;
    // Latest first: a later component's cut removed what an earlier one had there.
    for (size_t k = fused.size(); k-- > 0 && group == kNone;) {
      const Fused& f = fused[k];
      const Vec3 d = sub(c, f.pose.centre);
      const double x = dot(d, f.pose.right), y = dot(d, f.pose.up), z = dot(d, f.pose.normal);
      if (x < f.lo[0] || x > f.hi[0] || y < f.lo[1] || y > f.hi[1] || z < f.z_min - h ||
          z > f.z_max + h || !ring_contains(f.rim, {x, y}))
        continue;
      for (const auto& q : f.triangles) {
        if (distance(c, closest_point_on_triangle(c, q[0], q[1], q[2])) <= h) {
          group = group_of_fused[k];
          break;
        }
      }
    }
    out.add_triangle(tri, kNone, group);
  }
  fusion::group_surfaces_by_normal(out);
  return out;
}

}  // namespace semanticmesh::baselines
