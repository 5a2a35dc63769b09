// The one file that compiles CGAL for the baselines: the exact kernel, corefinement,
// self-intersection and orientation tests, hole filling.
#include "semanticmesh/baselines/boolean.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/corefinement.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Polygon_mesh_processing/triangulate_hole.h>
#include <CGAL/Surface_mesh.h>

#include <chrono>
#include <cmath>
#include <exception>
#include <map>
#include <memory>
#include <utility>

#include "baseline_try.hpp"
#include "semanticmesh/core/semantic.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/mesh/mesh.hpp"

namespace semanticmesh::baselines {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using EK = CGAL::Exact_predicates_exact_constructions_kernel;
using EPoint = EK::Point_3;
using EMesh = CGAL::Surface_mesh<EPoint>;
using EFace = EMesh::Face_index;
using OriginMap = EMesh::Property_map<EFace, int32_t>;
using Clock = std::chrono::steady_clock;
using fusion::Failure;

// Where a face of the exact mesh came from: >= 0 the building soup's face; kCut the cut
// prism; <= -2 the closed component number -2 - origin.
constexpr int32_t kCut = -1;
int32_t component_origin(size_t record) {
  return -2 - static_cast<int32_t>(record);
}

// Carries face origins through corefinement: a split face's pieces and a face copied from
// the other operand keep the origin of the face they came from. CGAL copies visitors, so
// the state is shared.
struct OriginVisitor : PMP::Corefinement::Default_visitor<EMesh> {
  struct State {
    std::vector<std::pair<const EMesh*, OriginMap>> maps;
    int32_t splitting = kCut;
    OriginMap& map(const EMesh& m) {
      for (auto& [mesh, origin] : maps) {
        if (mesh == &m) return origin;
      }
      return maps.front().second;  // unreachable: every operand is registered
    }
  };
  std::shared_ptr<State> state = std::make_shared<State>();

  void before_subface_creations(EFace f, EMesh& tm) { state->splitting = state->map(tm)[f]; }
  void after_subface_created(EFace f, EMesh& tm) { state->map(tm)[f] = state->splitting; }
  void after_face_copy(EFace from, const EMesh& src, EFace to, EMesh& tgt) {
    state->map(tgt)[to] = state->map(src)[from];
  }
};

OriginMap origin_map(EMesh& m) {
  return m.add_property_map<EFace, int32_t>("f:origin", kCut).first;
}

// A soup that is a polygon mesh (or can be oriented into one) as an exact mesh; faces
// keep their order, so face i of the mesh is origins[i] of the soup.
std::string to_exact_mesh(const MeshSoup& soup, EMesh& mesh, std::vector<int32_t>& origins) {
  origins.clear();
  std::vector<EPoint> points;
  points.reserve(soup.positions.size());
  for (const Vec3& p : soup.positions)
    points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::array<size_t, 3>> polygons;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    const Tri& t = soup.triangles[f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;  // no face to keep
    for (int32_t v : t) {
      const Vec3& p = soup.positions[v];
      if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
        return "it has a non-finite coordinate";
    }
    polygons.push_back({size_t(t[0]), size_t(t[1]), size_t(t[2])});
    origins.push_back(static_cast<int32_t>(f));
  }
  if (polygons.empty()) return "it has no faces";
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    // Orienting may copy vertices of non-manifold fans; faces stay in their order.
    PMP::orient_polygon_soup(points, polygons);
    if (polygons.size() != origins.size() || !PMP::is_polygon_soup_a_polygon_mesh(polygons))
      return "it is not an oriented 2-manifold (repair_soup makes one)";
  }
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (mesh.number_of_faces() != origins.size()) return "it is not an oriented 2-manifold";
  // Points no face uses become isolated vertices, and CGAL 5.5's volume test
  // (does_bound_a_volume) reads the face of each vertex's halfedge: on a null one it
  // crashed (a photogrammetric building's OBJ keeps the points of dropped faces). Face
  // indices stay as they are.
  for (auto v : mesh.vertices()) {
    if (mesh.is_isolated(v)) mesh.remove_vertex(v);
  }
  OriginMap origin = origin_map(mesh);
  for (EFace f : mesh.faces())
    origin[f] = origins[f.idx()];
  return {};
}

// Why the mesh does not bound a volume, or empty when it does.
std::string volume_problem(const EMesh& mesh) {
  if (!CGAL::is_closed(mesh)) {
    size_t border = 0, loops = 0;
    std::vector<bool> seen(mesh.number_of_halfedges(), false);
    for (auto h : mesh.halfedges()) {
      if (!mesh.is_border(h) || seen[h.idx()]) continue;
      ++loops;
      for (auto g : CGAL::halfedges_around_face(h, mesh)) {
        seen[g.idx()] = true;
        ++border;
      }
    }
    return "it is open (" + std::to_string(border) + " border edges in " + std::to_string(loops) +
           " loops; close_holes fills them)";
  }
  if (PMP::does_self_intersect(mesh)) return "it intersects itself";
  if (!PMP::does_bound_a_volume(mesh))
    return "its faces do not face outwards (inside out, or shells oriented inconsistently)";
  return {};
}

Vec3 to_vec(const EPoint& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())};
}

}  // namespace

Result<HoleFilling> close_holes(const MeshSoup& building) {
  Result<Mesh> mesh = build_mesh(building);
  if (!mesh) {
    Result<HoleFilling> r;
    r.diagnostics.error("", 0,
                        "close_holes: the building is not an oriented 2-manifold (repair_soup "
                        "makes one)");
    r.diagnostics.append(mesh.diagnostics);
    return r;
  }
  SurfaceMesh& sm = mesh->surface();
  std::vector<HalfedgeIndex> holes;
  std::vector<bool> seen(sm.number_of_halfedges(), false);
  for (HalfedgeIndex h : sm.halfedges()) {
    if (!sm.is_border(h) || seen[h.idx()]) continue;
    holes.push_back(h);
    for (HalfedgeIndex g : CGAL::halfedges_around_face(h, sm))
      seen[g.idx()] = true;
  }
  HoleFilling out;
  out.soup = building;
  out.holes = holes.size();
  Diagnostics diagnostics;
  for (HalfedgeIndex h : holes) {
    std::vector<FaceIndex> faces;
    size_t edges = 0;
    for ([[maybe_unused]] HalfedgeIndex g : CGAL::halfedges_around_face(h, sm))
      ++edges;
    try {
      // A nearly planar loop (a missing floor) gets a 2D constrained Delaunay
      // triangulation, which never makes the zero-area faces a 3D search can pick there.
      PMP::triangulate_hole(sm, h, std::back_inserter(faces),
                            CGAL::parameters::use_2d_constrained_delaunay_triangulation(true));
    } catch (const std::exception& e) {
      faces.clear();
      diagnostics.warning("", 0, "close_holes: filling a hole threw: " + std::string(e.what()));
    }
    if (faces.empty()) {
      diagnostics.warning(
          "", 0, "close_holes: a hole of " + std::to_string(edges) + " edges could not be filled");
      continue;
    }
    ++out.holes_filled;
    for (FaceIndex f : faces) {
      Tri t;
      int k = 0;
      for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
        t[k++] = static_cast<int32_t>(v.idx());
      out.soup.add_triangle(t);
      ++out.faces_added;
    }
  }
  return make_result(std::move(out), std::move(diagnostics));
}

struct BooleanFuser::Impl {
  MeshSoup base;  // the building as given: groups, materials, texture coordinates
  std::map<std::string, Component> library;
  BooleanOptions options;
  EMesh mesh;
  fusion::Problem problem;  // the building's: then every fuse fails with it
  double setup_seconds = 0;
  std::vector<std::string> component_groups;  // per fused component record

  BaselineResult fuse(const Placement& pl, int instance);
  MeshSoup to_soup() const;
};

BooleanFuser::BooleanFuser(const MeshSoup& building, std::vector<Component> library,
                           BooleanOptions options)
    : impl_(std::make_unique<Impl>()) {
  const auto start = Clock::now();
  Impl& m = *impl_;
  m.base = building;
  m.options = options;
  for (Component& c : library) {
    const std::string name = c.spec.name;
    m.library.emplace(name, std::move(c));
  }
  try {
    std::vector<int32_t> origins;
    std::string why = to_exact_mesh(building, m.mesh, origins);
    if (why.empty()) why = volume_problem(m.mesh);
    if (!why.empty())
      m.problem = {Failure::BuildingNotAVolume, "the building does not bound a volume: " + why};
  } catch (const std::exception& e) {
    m.problem = {Failure::BaselineThrew,
                 "the building could not be made an exact mesh: " + std::string(e.what())};
  }
  m.setup_seconds = seconds_since(start);
}

BooleanFuser::~BooleanFuser() = default;

const std::string& BooleanFuser::problem() const {
  return impl_->problem.message;
}
double BooleanFuser::setup_seconds() const {
  return impl_->setup_seconds;
}
size_t BooleanFuser::face_count() const {
  return impl_->mesh.number_of_faces();
}
BaselineResult BooleanFuser::fuse(const Placement& placement, int instance) {
  return impl_->fuse(placement, instance);
}
MeshSoup BooleanFuser::mesh() const {
  return impl_->to_soup();
}

BaselineResult BooleanFuser::Impl::fuse(const Placement& pl, int instance) {
  BaselineTry attempt(pl, mesh.number_of_faces());
  BaselineResult& r = attempt.result();
  const Component* component = nullptr;
  fusion::Attempt<PosedSolids> solids = solids_for(problem, library, pl, options.solid, component);
  if (!solids) return attempt.fail(solids.problem);

  try {
    EMesh cut, closed;
    std::vector<int32_t> unused;
    std::string why = to_exact_mesh(solids->cut, cut, unused);
    if (why.empty()) why = volume_problem(cut);
    if (!why.empty())
      return attempt.fail(
          {Failure::SolidNotAVolume, "the cut prism does not bound a volume: " + why});
    why = to_exact_mesh(solids->closed, closed, unused);
    if (why.empty()) why = volume_problem(closed);
    if (!why.empty()) {
      return attempt.fail(
          {Failure::SolidNotAVolume, "the closed component does not bound a volume: " + why});
    }
    const size_t record = component_groups.size();
    OriginMap cut_origin = origin_map(cut), closed_origin = origin_map(closed);
    for (EFace f : cut.faces())
      cut_origin[f] = kCut;
    for (EFace f : closed.faces())
      closed_origin[f] = component_origin(record);

    // On a copy: a Boolean that fails leaves its operands corefined, and a failed
    // component must leave the building as it was.
    EMesh work = mesh;
    // No throw_on_self_intersection: the building was checked once, both solids just now,
    // and a corefinement of volumes gives a volume; the check costs 4x the Boolean itself.
    OriginVisitor visitor;
    visitor.state->maps = {{&work, origin_map(work)}, {&cut, cut_origin}, {&closed, closed_origin}};
    if (!PMP::corefine_and_compute_difference(work, cut, work,
                                              CGAL::parameters::visitor(visitor))) {
      return attempt.fail({Failure::NonManifoldResult,
                           "the Boolean difference with the cut prism would not be a 2-manifold"});
    }
    work.collect_garbage();
    if (!PMP::corefine_and_compute_union(work, closed, work, CGAL::parameters::visitor(visitor))) {
      return attempt.fail(
          {Failure::NonManifoldResult,
           "the Boolean union with the closed component would not be a 2-manifold"});
    }
    work.collect_garbage();
    // Exact coordinates now, so the lazy kernel drops the construction history of every
    // new point instead of growing it edit after edit.
    for (auto v : work.vertices())
      (void)CGAL::exact(work.point(v));
    mesh = std::move(work);
    component_groups.push_back(group_name(component->spec.semantic, instance));
    r.group = component_groups.back();
  } catch (const std::exception& e) {
    return attempt.fail({Failure::BaselineThrew, "the Boolean threw: " + std::string(e.what())});
  }
  attempt.fused(mesh.number_of_faces());
  const auto [origin, found] = mesh.property_map<EFace, int32_t>("f:origin");
  const int32_t mine = component_origin(component_groups.size() - 1);
  for (EFace f : mesh.faces())
    r.component_faces += found && origin[f] == mine;
  return r;
}

MeshSoup BooleanFuser::Impl::to_soup() const {
  if (problem) return base;  // nothing was fused, and the exact mesh may be partial
  MeshSoup out;
  out.materials = base.materials;
  out.material_libraries = base.material_libraries;
  out.groups = base.groups;
  out.frame = base.frame;
  std::vector<int32_t> record_group;
  for (const std::string& name : component_groups)
    record_group.push_back(out.group_index(name));
  out.texcoords = base.texcoords;
  const auto [origin, found] = mesh.property_map<EFace, int32_t>("f:origin");
  if (!found) return out;

  // Vertices in index order, only those faces use.
  std::vector<int32_t> index(mesh.number_of_vertices() + mesh.number_of_removed_vertices(), kNone);
  for (EFace f : mesh.faces()) {
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      index[v.idx()] = 0;
  }
  for (auto v : mesh.vertices()) {
    if (index[v.idx()] == kNone) continue;
    index[v.idx()] = static_cast<int32_t>(out.positions.size());
    out.positions.push_back(to_vec(mesh.point(v)));
  }
  // A corner on a face the Boolean split takes its texture coordinate by barycentric
  // interpolation in the building face it lies in; one per (vertex, building face).
  std::map<std::pair<int32_t, int32_t>, int32_t> new_uv;
  for (EFace f : mesh.faces()) {
    Tri t;
    int k = 0;
    for (auto v : CGAL::vertices_around_face(mesh.halfedge(f), mesh))
      t[k++] = index[v.idx()];
    const int32_t o = origin[f];
    int32_t group = kNone, material = kNone;
    Tri uv{kNone, kNone, kNone};
    if (o >= 0) {
      group = base.face_group.empty() ? kNone : base.face_group[o];
      material = base.face_material.empty() ? kNone : base.face_material[o];
      const Tri& src = base.triangles[o];
      const Tri src_uv = static_cast<size_t>(o) < base.triangle_texcoords.size()
                             ? base.triangle_texcoords[o]
                             : Tri{kNone, kNone, kNone};
      if (src_uv[0] != kNone && src_uv[1] != kNone && src_uv[2] != kNone) {
        const Vec3 &a = base.positions[src[0]], &b = base.positions[src[1]],
                   &c = base.positions[src[2]];
        for (int i = 0; i < 3; ++i) {
          const Vec3& p = out.positions[t[i]];
          if (p == a || p == b || p == c) {
            uv[i] = src_uv[p == a ? 0 : p == b ? 1 : 2];
            continue;
          }
          auto [slot, fresh] = new_uv.try_emplace({t[i], o}, kNone);
          if (fresh) {
            const Vec3 e0 = sub(b, a), e1 = sub(c, a), e2 = sub(p, a);
            const double d00 = dot(e0, e0), d01 = dot(e0, e1), d11 = dot(e1, e1);
            const double d20 = dot(e2, e0), d21 = dot(e2, e1);
            const double den = d00 * d11 - d01 * d01;
            const double wb = den != 0 ? (d11 * d20 - d01 * d21) / den : 0;
            const double wc = den != 0 ? (d00 * d21 - d01 * d20) / den : 0;
            const Vec2 &ta = base.texcoords[src_uv[0]], &tb = base.texcoords[src_uv[1]],
                       &tc = base.texcoords[src_uv[2]];
            const double wa = 1 - wb - wc;
            slot->second = static_cast<int32_t>(out.texcoords.size());
            out.texcoords.push_back(
                {wa * ta[0] + wb * tb[0] + wc * tc[0], wa * ta[1] + wb * tb[1] + wc * tc[1]});
          }
          uv[i] = slot->second;
        }
      }
    } else if (o <= -2) {
      group = record_group[static_cast<size_t>(-2 - o)];
    }
    out.add_triangle(t, material, group, uv);
  }
  return out;
}

}  // namespace semanticmesh::baselines
