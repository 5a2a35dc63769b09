#include "semanticmesh/fusion/fuser.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/box_intersection_d.h>
#include <CGAL/intersections.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "embed.hpp"
#include "footprint.hpp"
#include "patch.hpp"
#include "photo_texture.hpp"
#include "plane2d.hpp"
#include "rigid_fit.hpp"
#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/deform.hpp"
#include "semanticmesh/fusion/pose.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "split_rim.hpp"
#include "surface_scale.hpp"

namespace semanticmesh::fusion {
namespace {

// Triangles are copied into the tree: faces removed by later fusions must not be read
// through the mesh (a face-graph primitive would follow their dead halfedges).
using TriangleList = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleList::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

// Faces turned more than 60 degrees from the wall (ground, roof, the next wall round a
// corner) are left out of the frames' smoothing; the sharp-edge test sees them all.
constexpr double kWallCos = 0.5;

constexpr const char* kCrossesCrease =
    "the rim crosses a sharp edge (a roof edge or a building corner): a flat component cannot "
    "follow it; one bent over the edge (the library's cornice) can";

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0)) * 180 / std::numbers::pi;
}
Vec3 to_vec(const Point3& p) {
  return {p.x(), p.y(), p.z()};
}
Point3 to_point(const Vec3& v) {
  return {v[0], v[1], v[2]};
}

struct LibraryEntry {
  Component component;
  std::vector<int32_t> rim;            // the boundary loop, in its order
  int32_t material = kNone;            // its class colour, in the building mesh's material table
  std::vector<int32_t> own_materials;  // the component's materials there (once added)
  std::vector<Vec2> rim_uv;            // its texture coordinate at each rim vertex
  // A rim that does not lie in one plane (a cornice over the eaves): the component is
  // made for an edge of the building and is fused on both of its faces (see locate).
  bool bent = false;
  std::vector<bool> corners;  // bent rims: per rim vertex, whether the rim turns there in 3D
};

// Whether a rim is bent: it leaves its plane by more than a tenth of its smaller side.
bool rim_is_bent(const MeshSoup& c, const std::vector<int32_t>& rim) {
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (int32_t v : rim) {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], c.positions[v][k]);
      hi[k] = std::max(hi[k], c.positions[v][k]);
    }
  }
  return !rim.empty() && hi[2] - lo[2] > 0.1 * std::min(hi[0] - lo[0], hi[1] - lo[1]);
}

// The library texture coordinate at each rim vertex (from the first face corner there),
// for rim points that moved along the rim or were inserted on it.
std::vector<Vec2> rim_texcoords(const MeshSoup& c, const std::vector<int32_t>& rim) {
  std::vector<Vec2> uv(rim.size(), Mesh::no_uv());
  std::unordered_map<int32_t, size_t> at;
  for (size_t k = 0; k < rim.size(); ++k)
    at.emplace(rim[k], k);
  for (size_t f = 0; f < c.triangle_texcoords.size() && f < c.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const auto it = at.find(c.triangles[f][k]);
      const int32_t t = c.triangle_texcoords[f][k];
      if (it != at.end() && t != kNone && !Mesh::has_uv(uv[it->second]))
        uv[it->second] = c.texcoords[t];
    }
  }
  return uv;
}

// What one face of a fused component looks like: its material and corner uv.
struct FaceLook {
  int32_t material = kNone;
  std::array<Vec2, 3> uv{Mesh::no_uv(), Mesh::no_uv(), Mesh::no_uv()};
};

// Sets the texture coordinates of face f's corners: corner k (at vertex v[k]) gets uv[k].
void set_corner_uv(Mesh& mesh, FaceIndex f, const std::array<VertexIndex, 3>& v,
                   const std::array<Vec2, 3>& uv) {
  const SurfaceMesh& sm = mesh.surface();
  for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
    for (int k = 0; k < 3; ++k) {
      if (sm.target(h) == v[k]) mesh.uv()[h] = uv[k];
    }
  }
}

// A face taken out by a fusion, as it was, so the edit can be undone.
struct Removed {
  std::array<VertexIndex, 3> v;
  std::array<Point3, 3> p;
  std::array<Vec2, 3> uv;
  int32_t material, group;
};

// One component's edit of the mesh while it is under way: what went, what came.
struct Edit {
  std::vector<Removed> removed;
  std::vector<FaceIndex> new_faces;
  std::vector<VertexIndex> new_vertices;
  void clear() {
    removed.clear();
    new_faces.clear();
    new_vertices.clear();
  }
  bool empty() const { return removed.empty() && new_faces.empty() && new_vertices.empty(); }
};

// Where a component meets the wall (step 2 at the component's scale).
struct Site {
  detail::Footprint footprint;             // the rim over the wall's plane (a robust fit)
  std::vector<FaceIndex> under;            // faces under the component: removed unjudged
  std::unordered_set<uint32_t> under_set;  // the same, by index
  FaceIndex seed_face;                     // where the patch grows from
  Vec3 seed_point{0, 0, 0};
};

// Step 1's result: the library entry and the component posed in the mesh frame.
struct Posed {
  LibraryEntry* entry = nullptr;
  ComponentPose pose;
  std::vector<Vec3> rim3d;  // the posed rim ∂Q
};

// Steps 3-5's result: the patch, the surface seen at the component's scale, u, and the
// rim embedded in it.
struct Fit {
  double radius = 0;
  detail::Patch patch;
  std::vector<detail::FaceSample> samples;                // per patch face
  std::optional<detail::SmoothedNormals> smooth, crease;  // frames; the sharp-edge test
  detail::HeightFit wall;  // a flat component's wall over the patch (its frames)
  std::vector<Vec2> u;
  Vec3 plane_origin{0, 0, 0}, plane_x{1, 0, 0}, plane_y{0, 1, 0};  // the frame ∂q is drawn in
  detail::Embedding emb;
};

// What step 8 knew of the mesh before it changed it, for the validation.
struct Stitched {
  std::map<uint32_t, Point3> touched_vertices;  // Euler::remove_face drops isolated ones
  std::set<std::pair<Point3, Point3>> border_before;
  std::vector<VertexIndex> comp_vertex;  // mesh vertex of each component vertex
};

// The share of the closed polyline's length where `flagged` holds: an edge counts in
// full when both its ends are flagged, half when one is.
double share_of_length(const std::vector<Vec3>& loop, const std::vector<bool>& flagged) {
  double length = 0, share = 0;
  for (size_t i = 0; i < loop.size(); ++i) {
    const size_t j = (i + 1) % loop.size();
    const double l = distance(loop[i], loop[j]);
    length += l;
    share += l * 0.5 * (static_cast<double>(flagged[i]) + static_cast<double>(flagged[j]));
  }
  return length > 0 ? share / length : 0;
}

double median_edge_length(const PatchGeometry& g) {
  std::vector<double> len;
  for (const Tri& t : g.triangles) {
    for (int k = 0; k < 3; ++k)
      len.push_back(norm(sub(g.positions[t[(k + 1) % 3]], g.positions[t[k]])));
  }
  return detail::upper_median(len, 0);
}

// Barycentric coordinates of p (on the triangle's plane) in triangle abc.
Vec3 barycentric3(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 v0 = sub(b, a), v1 = sub(c, a), v2 = sub(p, a);
  const double d00 = dot(v0, v0), d01 = dot(v0, v1), d11 = dot(v1, v1);
  const double d20 = dot(v2, v0), d21 = dot(v2, v1);
  const double den = d00 * d11 - d01 * d01;
  if (!(std::abs(den) > 0)) return {1, 0, 0};  // degenerate: its first corner
  const double v = (d11 * d20 - d01 * d21) / den, w = (d00 * d21 - d01 * d20) / den;
  return {1 - v - w, v, w};
}

// Per rim vertex, whether the rim turns there (by more than a degree).
std::vector<bool> rim_corners(const MeshSoup& c, const std::vector<int32_t>& rim) {
  const size_t n = rim.size();
  std::vector<bool> out(n, false);
  for (size_t k = 0; k < n; ++k) {
    const Vec3& p = c.positions[rim[(k + n - 1) % n]];
    const Vec3& q = c.positions[rim[k]];
    const Vec3& r = c.positions[rim[(k + 1) % n]];
    const Vec3 a = sub(q, p), b = sub(r, q);
    out[k] = norm(a) > 0 && norm(b) > 0 &&
             dot(a, b) < std::cos(std::numbers::pi / 180) * norm(a) * norm(b);
  }
  return out;
}

bool is_component_class(SemanticClass c) {
  return c == SemanticClass::Window || c == SemanticClass::Door ||
         c == SemanticClass::BuildingInstallation;
}

}  // namespace

struct Fuser::Impl {
  Mesh& mesh;
  FuseOptions options;
  std::optional<FuseOptions::Frames> forced_frames;  // set while retrying with the other frames
  bool zip_bands = true;         // false while retrying with the rim's split bands fanned
  bool project_on_wall = false;  // true while retrying a flat component with u projected
  std::map<std::string, LibraryEntry> library;
  TriangleList triangles;  // the faces as they were when the Fuser was made
  std::vector<FaceIndex> triangle_face;
  Tree tree;

  Impl(Mesh& m, std::vector<Component> lib, FuseOptions o) : mesh(m), options(o) {
    for (Component& c : lib) {
      LibraryEntry e;
      const auto loops = border_loops(c.mesh);
      if (loops.size() == 1) e.rim = loops[0];
      e.rim_uv = rim_texcoords(c.mesh, e.rim);
      e.bent = rim_is_bent(c.mesh, e.rim);
      if (e.bent) e.corners = rim_corners(c.mesh, e.rim);
      e.component = std::move(c);
      library.emplace(e.component.spec.name, std::move(e));
    }
    SurfaceMesh& sm = mesh.surface();
    // Removed elements must keep their indices: the search tree still names old faces.
    sm.set_recycle_garbage(false);
    // Room for the edits: growing the element arrays copies all of them, and a full
    // mesh would pay that inside its first component (0.3 s on a 1M-face building).
    sm.reserve(sm.number_of_vertices() * 5 / 4, sm.number_of_edges() * 5 / 4,
               sm.number_of_faces() * 5 / 4);
    double area = 0;
    for (FaceIndex f : sm.faces()) {
      const HalfedgeIndex h = sm.halfedge(f);
      triangles.emplace_back(sm.point(sm.source(h)), sm.point(sm.target(h)),
                             sm.point(sm.target(sm.next(h))));
      triangle_face.push_back(f);
      area += std::sqrt(CGAL::to_double(triangles.back().squared_area()));
    }
    if (!triangles.empty()) {
      const double edge = std::sqrt(2 * area / static_cast<double>(triangles.size()));
      if (std::isfinite(edge) && edge > 0) cell = std::min(cell, 8 * edge);
    }
    tree.insert(triangles.cbegin(), triangles.cend());
    // Built here, not lazily by the first query: that cost is the building's, and timing
    // the first component with it would hide it as one slow component.
    tree.build();
    tree.accelerate_distance_queries();
  }

  int32_t component_material(LibraryEntry& e) {
    if (e.material != kNone) return e.material;
    auto& mats = mesh.materials();
    const std::string name = "component_" + e.component.spec.name;
    for (size_t i = 0; i < mats.size(); ++i) {
      if (mats[i].name == name) return e.material = static_cast<int32_t>(i);
    }
    Material m;
    m.name = name;
    switch (e.component.spec.semantic) {
      case SemanticClass::Window:
        m.diffuse = std::array<double, 3>{0.35, 0.45, 0.55};
        break;
      case SemanticClass::Door:
        m.diffuse = std::array<double, 3>{0.45, 0.3, 0.2};
        break;
      default:
        m.diffuse = std::array<double, 3>{0.7, 0.7, 0.68};
        break;
    }
    mats.push_back(m);
    return e.material = static_cast<int32_t>(mats.size() - 1);
  }

  // The component's own materials, added to the mesh's table once, as
  // "component_<name>_<material>" (so they cannot clash with the façade's).
  const std::vector<int32_t>& own_materials(LibraryEntry& e) {
    const auto& theirs = e.component.mesh.materials;
    if (e.own_materials.size() == theirs.size()) return e.own_materials;
    auto& mats = mesh.materials();
    for (const Material& m : theirs) {
      Material copy = m;
      copy.name = "component_" + e.component.spec.name + "_" + m.name;
      const auto found = std::find_if(mats.begin(), mats.end(),
                                      [&](const Material& x) { return x.name == copy.name; });
      if (found != mats.end()) {
        e.own_materials.push_back(static_cast<int32_t>(found - mats.begin()));
        continue;
      }
      mats.push_back(std::move(copy));
      e.own_materials.push_back(static_cast<int32_t>(mats.size() - 1));
    }
    return e.own_materials;
  }

  // Library look of component face `source` (a face of the library mesh); `corners` are
  // its vertices after the rim split. `rim_place`: the rim points that moved along the
  // rim or were inserted on it, at their place there (k + t: edge k, fraction t).
  FaceLook library_look(LibraryEntry& e, int32_t source, const Tri& corners,
                        const std::map<int32_t, double>& rim_place) {
    const MeshSoup& c = e.component.mesh;
    FaceLook look;
    if (source >= static_cast<int32_t>(c.face_material.size()) ||
        c.face_material[source] == kNone) {
      look.material = component_material(e);
      return look;
    }
    look.material = own_materials(e)[c.face_material[source]];
    if (source >= static_cast<int32_t>(c.triangle_texcoords.size())) return look;
    const Tri& t = c.triangles[source];
    const Tri& tc = c.triangle_texcoords[source];
    const auto uv_of = [&](int32_t v) {
      for (int k = 0; k < 3; ++k) {
        if (t[k] == v) return tc[k] == kNone ? Mesh::no_uv() : c.texcoords[tc[k]];
      }
      // Not a corner of its library face: the vertex the rim split added at its centroid.
      Vec2 mean{0, 0};
      for (int k = 0; k < 3; ++k) {
        if (tc[k] == kNone) return Mesh::no_uv();
        mean = {mean[0] + c.texcoords[tc[k]][0] / 3, mean[1] + c.texcoords[tc[k]][1] / 3};
      }
      return mean;
    };
    const size_t n = e.rim_uv.size();
    for (int k = 0; k < 3; ++k) {
      const auto moved = rim_place.find(corners[k]);
      if (moved == rim_place.end()) {
        look.uv[k] = uv_of(corners[k]);
        continue;
      }
      const auto j = static_cast<size_t>(std::floor(moved->second));
      const double f = moved->second - static_cast<double>(j);
      const Vec2 &ua = e.rim_uv[j % n], &ub = e.rim_uv[(j + 1) % n];
      look.uv[k] = {ua[0] + f * (ub[0] - ua[0]), ua[1] + f * (ub[1] - ua[1])};
    }
    return look;
  }

  std::unordered_map<std::string, int32_t> group_index;  // name -> index in mesh.groups()

  int32_t group_for(SemanticClass c, int instance) {
    const std::string name = group_name(c, instance);
    auto& groups = mesh.groups();
    if (group_index.empty()) {
      for (size_t i = 0; i < groups.size(); ++i)
        group_index.emplace(groups[i].name, static_cast<int32_t>(i));
    }
    auto [it, fresh] = group_index.try_emplace(name, static_cast<int32_t>(groups.size()));
    if (fresh) groups.push_back(parse_group_name(name));
    return it->second;
  }

  // Faces added since the tree was built, bucketed in a grid: the seed search and the
  // collision check look at the cells near the point only, so their cost does not grow
  // with the number of components fused before. Cells of 2 m, or eight of the mesh's
  // typical edges where it is finer (a dense real mesh, a model in its own small unit:
  // there 2 m cells would hold every component fused so far).
  double cell = 2.0;
  std::unordered_map<uint64_t, std::vector<FaceIndex>> added_cells;
  // for_each_added's "seen" marks, by face index: a stamp per call, not a set per call.
  mutable std::vector<uint32_t> seen_stamp;
  mutable uint32_t stamp = 0;

  static uint64_t cell_key(int64_t x, int64_t y, int64_t z) { return detail::cell_key(x, y, z); }
  int64_t cell_of(double v) const { return static_cast<int64_t>(std::floor(v / cell)); }

  void remember_added(FaceIndex f) {
    const SurfaceMesh& sm = mesh.surface();
    Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
    for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
      const Vec3 p = to_vec(sm.point(v));
      for (int k = 0; k < 3; ++k) {
        lo[k] = std::min(lo[k], p[k]);
        hi[k] = std::max(hi[k], p[k]);
      }
    }
    for (int64_t x = cell_of(lo[0]); x <= cell_of(hi[0]); ++x) {
      for (int64_t y = cell_of(lo[1]); y <= cell_of(hi[1]); ++y) {
        for (int64_t z = cell_of(lo[2]); z <= cell_of(hi[2]); ++z)
          added_cells[cell_key(x, y, z)].push_back(f);
      }
    }
  }

  // Calls `visit` once for each live face added since the tree was built whose cells meet
  // `box`, in the order they were added to their first cell.
  template <class Visit>
  void for_each_added(const CGAL::Bbox_3& box, Visit&& visit) const {
    const SurfaceMesh& sm = mesh.surface();
    if (seen_stamp.size() < sm.number_of_faces() + sm.number_of_removed_faces())
      seen_stamp.resize(2 * (sm.number_of_faces() + sm.number_of_removed_faces()), 0);
    if (++stamp == 0) {  // wrapped: every mark is stale
      std::fill(seen_stamp.begin(), seen_stamp.end(), 0);
      stamp = 1;
    }
    for (int64_t x = cell_of(box.xmin()); x <= cell_of(box.xmax()); ++x) {
      for (int64_t y = cell_of(box.ymin()); y <= cell_of(box.ymax()); ++y) {
        for (int64_t z = cell_of(box.zmin()); z <= cell_of(box.zmax()); ++z) {
          const auto it = added_cells.find(cell_key(x, y, z));
          if (it == added_cells.end()) continue;
          for (FaceIndex f : it->second) {
            if (sm.is_removed(f) || seen_stamp[f.idx()] == stamp) continue;
            seen_stamp[f.idx()] = stamp;
            visit(f);
          }
        }
      }
    }
  }

  // Closest live surface point to c within `reach` (the tree's faces, and the faces
  // added since); a null face when there is none.
  std::pair<FaceIndex, Vec3> closest(const Vec3& c, double reach) {
    const SurfaceMesh& sm = mesh.surface();
    auto [point, primitive] = tree.closest_point_and_primitive(to_point(c));
    const FaceIndex face = triangle_face[static_cast<size_t>(primitive - triangles.cbegin())];
    FaceIndex best_face = SurfaceMesh::null_face();
    Vec3 best = to_vec(point);
    double best_d = reach;
    if (!sm.is_removed(face) && norm(sub(best, c)) <= reach) {
      best_face = face;
      best_d = norm(sub(best, c));
    }
    for_each_added(
        {c[0] - best_d, c[1] - best_d, c[2] - best_d, c[0] + best_d, c[1] + best_d, c[2] + best_d},
        [&](FaceIndex f) {
          const HalfedgeIndex h = sm.halfedge(f);
          const Vec3 p = closest_point_on_triangle(c, to_vec(sm.point(sm.source(h))),
                                                   to_vec(sm.point(sm.target(h))),
                                                   to_vec(sm.point(sm.target(sm.next(h)))));
          const double d = distance(p, c);
          if (d <= best_d) {
            best_d = d;
            best_face = f;
            best = p;
          }
        });
    return {best_face, best};
  }

  // True when the new strip would reuse, in the same direction, an edge that a face the
  // rim does not touch already has: the flattened patch then lies over itself there.
  bool overlaps_untouched(const detail::Patch& patch, const detail::Embedding& emb) const {
    const SurfaceMesh& sm = mesh.surface();
    std::set<uint32_t> replaced;
    for (int32_t f : emb.replaced_faces)
      replaced.insert(patch.faces[f].idx());
    for (int32_t f : emb.inside_faces)
      replaced.insert(patch.faces[f].idx());
    for (const Tri& t : emb.strip) {
      for (int k = 0; k < 3; ++k) {
        const int32_t a = emb.original[t[k]], b = emb.original[t[(k + 1) % 3]];
        if (a == kNone || b == kNone) continue;
        const HalfedgeIndex h = sm.halfedge(patch.vertices[a], patch.vertices[b]);
        if (h != SurfaceMesh::null_halfedge() && !sm.is_border(h) &&
            !replaced.count(sm.face(h).idx())) {
          return true;
        }
      }
    }
    return false;
  }

  // The faces under the component near a rim edge that no strip triangle runs along
  // (within the edge's length of it, in space).
  std::vector<FaceIndex> under_near_bare_rim(const Site& site, const detail::Embedding& emb) const {
    std::set<std::pair<int32_t, int32_t>> edges;
    for (const Tri& t : emb.strip) {
      for (int k = 0; k < 3; ++k)
        edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
    }
    std::vector<FaceIndex> out;
    for (size_t i = 0; i < emb.rim.size(); ++i) {
      const int32_t a = emb.rim[i], b = emb.rim[(i + 1) % emb.rim.size()];
      if (edges.count(std::minmax(a, b))) continue;
      const Vec3 &pa = emb.positions[a], &pb = emb.positions[b];
      const double reach = std::max(norm(sub(pb, pa)), detail::under_margin(site.footprint));
      for (FaceIndex f : site.under) {
        const auto c = corners_of(f);
        const Vec3 m = scale(add(add(c[0], c[1]), c[2]), 1.0 / 3);
        const Vec3 ab = sub(pb, pa);
        const double len2 = dot(ab, ab);
        const double t = len2 > 0 ? std::clamp(dot(sub(m, pa), ab) / len2, 0.0, 1.0) : 0.0;
        if (norm(sub(m, add(pa, scale(ab, t)))) <= reach &&
            std::find(out.begin(), out.end(), f) == out.end())
          out.push_back(f);
      }
    }
    return out;
  }

  // The faces under the component that share an edge with a face that stays: neither
  // under the component, nor replaced by the strip, nor inside the rim in u.
  std::vector<FaceIndex> orphaned_under(const Site& site, const detail::Patch& patch,
                                        const detail::Embedding& emb) const {
    const SurfaceMesh& sm = mesh.surface();
    std::unordered_set<uint32_t> going(site.under_set);
    for (const auto* list : {&emb.replaced_faces, &emb.inside_faces}) {
      for (int32_t f : *list)
        going.insert(patch.faces[f].idx());
    }
    std::vector<FaceIndex> out;
    for (FaceIndex f : site.under) {
      for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
        const FaceIndex n = sm.face(sm.opposite(h));
        if (n != SurfaceMesh::null_face() && !going.count(n.idx())) {
          out.push_back(f);
          break;
        }
      }
    }
    return out;
  }

  Edit edit;  // the component's edit while it is under way (undone on any failure)

  // Tells options.on_step (tests inject failures there) which step begins.
  void step(const char* name) const {
    if (options.on_step) options.on_step(name);
  }

  // Undoes `edit`: the component leaves the mesh as it was (with new element indices).
  // Returns how many removed faces the mesh refused to take back (0 unless it is broken:
  // the caller reports them, never leaves a silent hole).
  size_t roll_back(Edit& e) {
    SurfaceMesh& sm = mesh.surface();
    for (FaceIndex f : e.new_faces) {
      if (!sm.is_removed(f)) CGAL::Euler::remove_face(sm.halfedge(f), sm);
    }
    for (VertexIndex v : e.new_vertices) {
      if (!sm.is_removed(v)) sm.remove_vertex(v);
    }
    // A vertex the removal left isolated was dropped: it comes back at its place.
    std::map<uint32_t, VertexIndex> back;
    size_t lost = 0;
    for (const Removed& rec : e.removed) {
      std::array<VertexIndex, 3> v = rec.v;
      for (int k = 0; k < 3; ++k) {
        if (!sm.is_removed(v[k])) continue;
        auto [it, fresh] = back.try_emplace(v[k].idx(), SurfaceMesh::null_vertex());
        if (fresh) it->second = sm.add_vertex(rec.p[k]);
        v[k] = it->second;
      }
      const FaceIndex f = sm.add_face(v[0], v[1], v[2]);
      if (f == SurfaceMesh::null_face()) {
        ++lost;
        continue;
      }
      remember_added(f);
      mesh.material()[f] = rec.material;
      mesh.group()[f] = rec.group;
      set_corner_uv(mesh, f, v, rec.uv);
    }
    e.clear();
    return lost;
  }

  static std::string lost_faces_note(size_t lost) {
    return "; internal error: the rollback could not restore " + std::to_string(lost) +
           " faces (the surface has a hole there)";
  }

  // Mean shape quality of the new patch V_i (strip and component): q of eq. 8.
  double patch_quality(const std::vector<FaceIndex>& faces) const {
    const SurfaceMesh& sm = mesh.surface();
    double q = 0;
    for (FaceIndex f : faces) {
      const HalfedgeIndex h = sm.halfedge(f);
      q += triangle_quality(to_vec(sm.point(sm.source(h))), to_vec(sm.point(sm.target(h))),
                            to_vec(sm.point(sm.target(sm.next(h)))));
    }
    return faces.empty() ? 0 : q / static_cast<double>(faces.size());
  }

  // fuse, with any exception inside it (a CGAL precondition, std::bad_alloc) caught
  // where it happens: the edit is undone and the placement reported failed.
  ComponentResult fuse_contained(const Placement& pl, int instance) {
    const auto start = Clock::now();
    std::string what;
    try {
      edit.clear();
      return fuse(pl, instance);
    } catch (const std::exception& e) {
      what = e.what();
    } catch (...) {
      what = "an unknown exception";
    }
    ComponentResult r;
    r.id = pl.id;
    r.component = pl.component;
    r.set(ComponentResult::Status::Failed,
          {Failure::InternalError,
           "internal error while fusing: " + what + "; the component was rolled back"});
    try {
      if (const size_t lost = roll_back(edit); lost > 0) r.reason += lost_faces_note(lost);
    } catch (const std::exception& e) {
      r.reason += std::string("; internal error: the rollback failed too: ") + e.what();
      edit.clear();
    }
    r.seconds = seconds_since(start);
    return r;
  }

  // Whether faces a and b intersect other than along what they share: PMP's test of a
  // pair in self_intersections (a shared edge: only if the two fold onto each other; a
  // shared vertex: if either's opposite edge meets the other; else any contact), restated
  // because CGAL keeps it internal and offers only the whole-range search around it.
  bool faces_intersect(FaceIndex a, FaceIndex b) const {
    const SurfaceMesh& sm = mesh.surface();
    const auto point = [&](VertexIndex v) { return sm.point(v); };
    HalfedgeIndex h = sm.halfedge(a);
    for (int i = 0; i < 3; ++i, h = sm.next(h)) {
      if (sm.face(sm.opposite(h)) != b) continue;
      const auto& p = point(sm.source(h));
      const auto& q = point(sm.target(h));
      const auto& r = point(sm.target(sm.next(h)));
      const auto& s = point(sm.target(sm.next(sm.opposite(h))));
      // Folded: coplanar, with the third corners r and s on the same side of pq.
      return CGAL::coplanar(p, q, r, s) && CGAL::coplanar_orientation(p, q, r, s) == CGAL::POSITIVE;
    }
    const HalfedgeIndex ha = sm.halfedge(a), hb = sm.halfedge(b);
    const std::array<VertexIndex, 3> va{sm.target(ha), sm.target(sm.next(ha)), sm.source(ha)};
    const std::array<VertexIndex, 3> vb{sm.target(hb), sm.target(sm.next(hb)), sm.source(hb)};
    const Kernel::Triangle_3 ta(point(va[0]), point(va[1]), point(va[2]));
    const Kernel::Triangle_3 tb(point(vb[0]), point(vb[1]), point(vb[2]));
    if (ta.is_degenerate() || tb.is_degenerate()) return false;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        if (va[i] != vb[j]) continue;
        const Kernel::Segment_3 sa(point(va[(i + 1) % 3]), point(va[(i + 2) % 3]));
        const Kernel::Segment_3 sb(point(vb[(j + 1) % 3]), point(vb[(j + 2) % 3]));
        return CGAL::do_intersect(ta, sb) || CGAL::do_intersect(tb, sa);
      }
    }
    return CGAL::do_intersect(ta, tb);
  }

  // The validation's geometric half, for the `fresh` faces in one sweep of boxes: their
  // pairs with each other and with every live face near them (the search tree's original
  // faces and the grid of added ones), not PMP's self-intersection of the whole
  // neighbourhood, which tested every pair of old faces there too. The first cut in the
  // order of the fresh faces, then of the others (by index): the same answer whatever
  // order the sweep meets the pairs in. `around` says the cut is the new patch against
  // itself or a face sharing a vertex with it; otherwise `hit` names what it cuts
  // ("window_0012 (fused before)", "the surface"). False when nothing is cut.
  struct Cut {
    bool around = false;
    std::string hit;
  };
  std::optional<Cut> first_cut(const std::vector<FaceIndex>& fresh) {
    const SurfaceMesh& sm = mesh.surface();
    if (fresh.empty()) return std::nullopt;
    std::unordered_set<uint32_t> mine, fresh_vertices;
    for (FaceIndex f : fresh) {
      mine.insert(f.idx());
      for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
        fresh_vertices.insert(v.idx());
    }
    // Fresh faces first (ids 0 .. fresh.size()), then the others near them.
    std::vector<FaceIndex> faces(fresh);
    using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, size_t>;
    std::vector<Box> new_boxes, old_boxes;
    CGAL::Bbox_3 all;
    for (size_t i = 0; i < fresh.size(); ++i) {
      const auto c = corners_of(fresh[i]);
      const CGAL::Bbox_3 b = to_point(c[0]).bbox() + to_point(c[1]).bbox() + to_point(c[2]).bbox();
      new_boxes.emplace_back(b, i);
      all += b;
    }
    std::vector<bool> touches_fresh(fresh.size(), true);
    for (FaceIndex f : faces_in_box(all)) {
      if (mine.count(f.idx())) continue;
      const auto c = corners_of(f);
      old_boxes.emplace_back(to_point(c[0]).bbox() + to_point(c[1]).bbox() + to_point(c[2]).bbox(),
                             faces.size());
      bool shares = false;
      for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm))
        shares = shares || fresh_vertices.count(v.idx()) > 0;
      faces.push_back(f);
      touches_fresh.push_back(shares);
    }
    constexpr size_t none = std::numeric_limits<size_t>::max();
    std::pair<size_t, size_t> first_around{none, 0}, first_other{none, 0};
    const auto test = [&](const Box& x, const Box& y) {
      size_t i = x.info(), j = y.info();
      if (i > j) std::swap(i, j);  // i is fresh
      std::pair<size_t, size_t>& first = touches_fresh[j] ? first_around : first_other;
      if (std::make_pair(i, j) >= first) return;
      if (faces_intersect(faces[i], faces[j])) first = {i, j};
    };
    CGAL::box_self_intersection_d(new_boxes.begin(), new_boxes.end(), test);
    CGAL::box_intersection_d(new_boxes.begin(), new_boxes.end(), old_boxes.begin(), old_boxes.end(),
                             test);
    if (first_around.first != none) return Cut{true, {}};
    if (first_other.first == none) return std::nullopt;
    const int32_t grp = mesh.group()[faces[first_other.second]];
    if (grp != kNone && is_component_class(mesh.groups()[grp].semantic))
      return Cut{false, mesh.groups()[grp].name + " (fused before)"};
    return Cut{false, "the surface"};
  }

  // Whether the closed polyline `rim` runs, for more than options.max_crease_share of
  // its length, where the surface (normals seen at the crease scale) turns more than
  // max_normal_angle_deg from the wall's normal.
  bool crosses_crease(const std::vector<Vec3>& rim, const detail::SmoothedNormals& crease,
                      const Vec3& wall) const {
    std::vector<bool> turned(rim.size());
    for (size_t i = 0; i < rim.size(); ++i)
      turned[i] = angle_deg(crease.at(rim[i]), wall) > options.max_normal_angle_deg;
    return share_of_length(rim, turned) > options.max_crease_share;
  }

  // Live faces whose triangle meets `box`: the tree's (removed ones skipped) and the
  // faces added since it was built.
  std::vector<FaceIndex> faces_in_box(const CGAL::Bbox_3& box) {
    const SurfaceMesh& sm = mesh.surface();
    std::vector<Tree::Primitive_id> hits;
    tree.all_intersected_primitives(box, std::back_inserter(hits));
    std::vector<FaceIndex> out;
    for (const auto& id : hits) {
      const FaceIndex f = triangle_face[static_cast<size_t>(id - triangles.cbegin())];
      if (!sm.is_removed(f)) out.push_back(f);
    }
    for_each_added(box, [&](FaceIndex f) {
      const HalfedgeIndex h = sm.halfedge(f);
      const CGAL::Bbox_3 fb = sm.point(sm.source(h)).bbox() + sm.point(sm.target(h)).bbox() +
                              sm.point(sm.target(sm.next(h))).bbox();
      if (CGAL::do_overlap(fb, box)) out.push_back(f);
    });
    std::sort(out.begin(), out.end());  // a fixed order: the same result for any history
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }

  std::array<Vec3, 3> corners_of(FaceIndex f) const {
    const SurfaceMesh& sm = mesh.surface();
    const HalfedgeIndex h = sm.halfedge(f);
    return {to_vec(sm.point(sm.source(h))), to_vec(sm.point(sm.target(h))),
            to_vec(sm.point(sm.target(sm.next(h))))};
  }

  // The wall under a flat component's rim: a robust plane through the ring the rim lies
  // in, near the placement's normal; site.footprint is the rim over it.
  Problem fit_wall(const std::vector<detail::FaceSample>& ring, const ComponentPose& pose,
                   const std::vector<Vec3>& rim3d, double reach_back, Site& site) const {
    const detail::PlaneFit fit = detail::fit_plane_robust(ring, pose.normal);
    if (!fit.ok)
      return {Failure::OffTheFacade, "off the facade: no surface around the component's rim"};
    if (dot(fit.normal, pose.normal) <= 0)
      return {Failure::NormalIntoTheBuilding, "the normal points into the building"};
    if (const double a = angle_deg(fit.normal, pose.normal); a > options.max_normal_angle_deg) {
      return {Failure::NormalOffTheWall, "the placement's normal is " + format_double(a) +
                                             " degrees off the wall's under the rim (at most " +
                                             format_double(options.max_normal_angle_deg) + ")"};
    }
    site.footprint =
        detail::make_footprint(rim3d, pose.centre, pose.right, fit.origin, fit.normal, reach_back);
    return {};
  }

  // Why a bent rim does not lie on the surface (no problem when it does): each of its points
  // must have the surface within a quarter of the component's smaller side.
  Problem rim_off_surface(const std::vector<Vec3>& rim3d, const detail::Footprint& fp) {
    const double tolerance = options.bent_rim_tolerance_share * fp.min_size;
    double worst = 0;
    for (double d : distances_to_surface(rim3d, 4 * tolerance))
      worst = std::max(worst, std::min(d, 4 * tolerance));
    if (worst <= tolerance) return {};
    return {Failure::RimOffTheSurface,
            "the bent component's rim is " + format_double(worst) + " m off the surface (at most " +
                format_double(tolerance) +
                "): it is made for an edge of the building, posed with its normal on the "
                "bisector of the two faces and its centre on the edge"};
  }

  // The share of a flat rim's length that lies farther than a quarter of the component's
  // smaller side from any face: a rim over the eaves or past a corner runs in the air.
  double rim_share_off_surface(const std::vector<Vec3>& rim3d, const detail::Footprint& fp) {
    const double tolerance = options.bent_rim_tolerance_share * fp.min_size;
    const std::vector<double> d = distances_to_surface(rim3d, tolerance);
    std::vector<bool> off(rim3d.size());
    for (size_t i = 0; i < rim3d.size(); ++i)
      off[i] = d[i] > tolerance;
    return share_of_length(rim3d, off);
  }

  // Each point's distance to the nearest live face within `reach`; infinity where none is.
  std::vector<double> distances_to_surface(const std::vector<Vec3>& points, double reach) {
    std::vector<double> out;
    for (const Vec3& q : points) {
      const auto [face, p] = closest(q, reach);
      out.push_back(face == SurfaceMesh::null_face() ? std::numeric_limits<double>::infinity()
                                                     : distance(p, q));
    }
    return out;
  }

  // Why a placement cannot go where group `g` (a component's) lies.
  Problem overlaps(int32_t g) const {
    return {Failure::OverlapsAComponent, "overlaps " + mesh.groups()[g].name + ", fused before"};
  }

  // Step 2 at the component's scale: fills `site` or says why the placement has no place
  // on the wall: the rim's supporting plane (a robust fit over the ring the rim lies
  // in), the faces under the component (removed whatever they are), and the seed the
  // patch grows from.
  Problem locate(const Posed& posed, Site& site) {
    const ComponentPose& pose = posed.pose;
    const LibraryEntry& entry = *posed.entry;
    const std::vector<Vec3>& rim3d = posed.rim3d;
    // The surface nearest the centre.
    const auto [near_face, near_point] = closest(pose.centre, options.max_seed_distance);
    if (near_face == SurfaceMesh::null_face()) {
      return {Failure::OffTheFacade, "off the facade: no surface within " +
                                         format_double(options.max_seed_distance) +
                                         " m of the placement's centre"};
    }
    if (const int32_t g = mesh.group()[near_face];
        g != kNone && is_component_class(mesh.groups()[g].semantic)) {
      return overlaps(g);
    }
    // How far the posed component reaches behind its rim.
    double reach_back = 0;
    for (const Vec3& q : entry.component.mesh.positions) {
      reach_back = std::max(reach_back, -q[2] * pose.kz);
    }
    // First on the placement's own plane: the ring the rim lies in, a band of a quarter
    // of the component's smaller side either side of the rim.
    detail::Footprint fp = detail::make_footprint(rim3d, pose.centre, pose.right, pose.centre,
                                                  pose.normal, reach_back);
    if (!(fp.min_size > 0))
      return {Failure::RimWithoutExtent, "the component's rim has no extent on the wall"};
    // The faces that can matter: those near the posed rim's box, within the envelope.
    const double band = 0.25 * fp.min_size;
    const double reach = band + std::max(fp.back, fp.front);
    CGAL::Bbox_3 box;
    for (const Vec3& q : rim3d)
      box += to_point(q).bbox();
    box = CGAL::Bbox_3(box.xmin() - reach, box.ymin() - reach, box.zmin() - reach,
                       box.xmax() + reach, box.ymax() + reach, box.zmax() + reach);
    const std::vector<FaceIndex> candidates = faces_in_box(box);
    std::vector<detail::FaceSample> ring;
    std::vector<FaceIndex> ring_faces;
    for (FaceIndex f : candidates) {
      const int32_t g = mesh.group()[f];
      if (g != kNone && is_component_class(mesh.groups()[g].semantic)) continue;
      const auto c = corners_of(f);
      if (f != near_face && !detail::meets_rim(fp, c, band)) continue;
      detail::FaceSample s = detail::face_sample(c[0], c[1], c[2]);
      // A huge triangle counts as much as a piece of the band, not as all of its area.
      s.area = std::min(s.area, 4 * band * band);
      ring.push_back(s);
      ring_faces.push_back(f);
    }
    if (entry.bent) {
      // A bent component is made for an edge of the building: its own frame is the one
      // that fits both faces (no plane does), and its rim must lie on them.
      if (Problem off = rim_off_surface(rim3d, fp)) return off;
      site.footprint = fp;
    } else if (Problem problem = fit_wall(ring, pose, rim3d, reach_back, site)) {
      return problem;
    } else if (const double off = rim_share_off_surface(rim3d, site.footprint);
               off > options.max_crease_share) {
      char detail[96];
      std::snprintf(detail, sizeof detail, " (%.0f%% of it runs more than %.2f m from any face)",
                    100 * off, options.bent_rim_tolerance_share * site.footprint.min_size);
      return {Failure::CrossesASharpEdge, kCrossesCrease + std::string(detail)};
    }
    const detail::Footprint& wall = site.footprint;
    // The faces under the component; the seed: the nearest face of the ring that is not.
    const double margin = detail::under_margin(wall);
    double best = std::numeric_limits<double>::infinity();
    site.seed_face = SurfaceMesh::null_face();
    for (FaceIndex f : candidates) {
      const auto c = corners_of(f);
      if (!detail::under_footprint(wall, c[0], c[1], c[2], margin)) continue;
      const int32_t g = mesh.group()[f];
      if (g != kNone && is_component_class(mesh.groups()[g].semantic)) return overlaps(g);
      site.under.push_back(f);
      site.under_set.insert(f.idx());
    }
    for (FaceIndex f : ring_faces) {
      if (site.under_set.count(f.idx())) continue;
      const auto c = corners_of(f);
      const Vec3 p = closest_point_on_triangle(wall.origin, c[0], c[1], c[2]);
      const double d = distance(p, wall.origin);
      if (d < best) {
        best = d;
        site.seed_face = f;
        site.seed_point = p;
      }
    }
    if (site.seed_face == SurfaceMesh::null_face()) {
      if (site.under_set.count(near_face.idx()))
        return {Failure::NoSurfaceBeyondTheRim,
                "the surface under the component does not reach beyond its rim"};
      site.seed_face = near_face;
      site.seed_point = near_point;
    }
    return {};
  }

  // The steps of fuse, in order (defined below it).
  ComponentResult fuse(const Placement& pl, int instance);
  Problem pose_component(const Placement& pl, Posed& posed);
  void seat_on_edge(Posed& posed);
  Problem fit_patch(const Posed& posed, Site& site, double base_radius, Fit& fit);
  void see_at_component_scale(const Posed& posed, const Site& site, Fit& fit) const;
  void parameterize(const Posed& posed, const Site& site, Fit& fit) const;
  std::vector<Vec2> draw_rim(const Posed& posed, const Site& site, Fit& fit) const;
  std::vector<Vec2> rim_through_surface(const Posed& posed, const Fit& fit) const;
  void embed(const Posed& posed, const Site& site, const std::vector<Vec2>& rim2d, Fit& fit) const;
  bool release_orphans(Site& site, const Fit& fit) const;
  double rim_noise(const Posed& posed, const Fit& fit) const;
  void seat_rim_on_wall(const Site& site, Fit& fit) const;
  void lower_strip_near_rim(const Site& site, const detail::HeightFit& wall, double tolerance,
                            Fit& fit) const;
  std::string deform(const Posed& posed, const Site& site, const Fit& fit,
                     const detail::SplitComponent& split, std::vector<Vec3>& out,
                     ComponentResult& r) const;
  std::vector<FaceLook> dress(const Placement& pl, LibraryEntry& entry, const Fit& fit,
                              const detail::SplitComponent& split, ComponentResult& r);
  Problem stitch(const Posed& posed, const Site& site, const Fit& fit,
                 const detail::SplitComponent& split, const std::vector<Vec3>& deformed,
                 const std::vector<FaceLook>& looks, int instance, Stitched& out);
  Problem validate(const Stitched& stitched);
  void commit(const Posed& posed, const Site& site, const detail::SplitComponent& split,
              const std::vector<Vec3>& deformed, const Stitched& stitched, int instance,
              ComponentResult& r);
};

Fuser::Fuser(Mesh& mesh, std::vector<Component> library, FuseOptions options)
    : impl_(std::make_unique<Impl>(mesh, std::move(library), options)) {}
Fuser::~Fuser() = default;

ComponentResult Fuser::fuse(const Placement& placement, int instance) {
  // A patch that intersects the surface around it is tried again, until one fuses or
  // fails for another reason: with Auto frames, with the other frames (on a bulging façade
  // the rigid component frame often clears the bulge where the surface frames bend the
  // component into it, and vice versa); then with the rim's split bands fanned rather
  // than zipped (split_rim.hpp), each way round; last, a flat component with u the
  // projection on the wall (where the wall's quadric bends the frames over a bulge, u and
  // the projection part by a centimetre or two near the rim, and a strip vertex u puts
  // outside the rim may lie under the component's frame). If none fuses, the first try's
  // reason is the result.
  const auto intersects = [](const ComponentResult& c) {
    return c.status == ComponentResult::Status::Failed && c.failure == Failure::IntersectsTheMesh;
  };
  Impl& impl = *impl_;
  ComponentResult first = impl.fuse_contained(placement, instance);
  const bool auto_frames = impl.options.frames == FuseOptions::Frames::Auto;
  const FuseOptions::Frames other =
      first.frames == "surface" ? FuseOptions::Frames::Component : FuseOptions::Frames::Surface;
  struct Retry {
    bool zip, other_frames, projection;
  };
  const std::array<Retry, 4> retries{
      {{true, true, false}, {false, false, false}, {false, true, false}, {true, false, true}}};
  double seconds = first.seconds;
  for (const auto& [zip, other_frames, projection] : retries) {
    if (!intersects(first) || (other_frames && !auto_frames)) continue;
    impl.zip_bands = zip;
    if (other_frames) impl.forced_frames = other;
    impl.project_on_wall = projection;
    ComponentResult r = impl.fuse_contained(placement, instance);
    impl.zip_bands = true;
    impl.forced_frames.reset();
    impl.project_on_wall = false;
    seconds += r.seconds;
    if (r.status == ComponentResult::Status::Fused) {
      r.seconds = seconds;
      return r;
    }
    if (!intersects(r)) break;
  }
  first.seconds = seconds;
  return first;
}

double Fuser::distance_to_surface(const Vec3& point, double reach) {
  const auto [face, p] = impl_->closest(point, reach);
  return face == SurfaceMesh::null_face() ? std::numeric_limits<double>::infinity()
                                          : norm(sub(p, point));
}

// The method, step by step (method.md, the paper's section 3): each step a function of
// Fuser::Impl below, in this order. A step that finds no way on returns why.
ComponentResult Fuser::Impl::fuse(const Placement& pl, int instance) {
  const auto start = Clock::now();
  ComponentResult r;
  r.id = pl.id;
  r.component = pl.component;
  const auto finish = [&](ComponentResult::Status status, Problem why) {
    r.set(status, std::move(why));
    r.seconds = seconds_since(start);
    return r;
  };
  const auto reject = [&](Problem why) {
    return finish(ComponentResult::Status::Rejected, std::move(why));
  };

  step("pose");  // 1: the component posed in the mesh frame
  Posed posed;
  if (Problem problem = pose_component(pl, posed)) return reject(std::move(problem));
  if (posed.entry->bent) seat_on_edge(posed);
  r.patch_radius = options.radius_factor * 0.5 * std::hypot(pl.width, pl.height);

  step("locate");  // 2: where it meets the wall, at its scale; what lies under it
  Site site;
  if (Problem problem = locate(posed, site)) return reject(std::move(problem));

  step("patch");  // 3-5: patch, parameterization, the rim embedded in it
  Fit fit;
  if (Problem problem = fit_patch(posed, site, r.patch_radius, fit))
    return reject(std::move(problem));
  r.patch_radius = fit.radius;
  r.rim_noise = rim_noise(posed, fit);
  if (!posed.entry->bent) seat_rim_on_wall(site, fit);

  step("split rim");  // 5 (end): the component's rim split where ∂q met patch edges
  detail::SplitComponent split;
  MeshSoup comp = posed.entry->component.mesh;
  for (Vec3& q : comp.positions)
    q = posed.pose.apply(q);
  if (Problem problem =
          detail::split_component_rim(comp, posed.entry->rim, fit.emb, split, zip_bands))
    return reject(std::move(problem));

  step("deform");  // 6: the component deformed, its rim pinned to the embedded rim
  std::vector<Vec3> deformed;
  if (std::string problem = deform(posed, site, fit, split, deformed, r); !problem.empty())
    return finish(ComponentResult::Status::Failed,
                  {Failure::DeformationFailed, "deformation failed: " + problem});
  const std::vector<FaceLook> looks = dress(pl, *posed.entry, fit, split, r);

  step("stitch");  // 8: S_i = (S_{i-1} \ U_i) ∪ V_i
  Stitched stitched;
  Problem problem = stitch(posed, site, fit, split, deformed, looks, instance, stitched);

  step("validate");  // no new border, no self-intersection, nothing cut
  if (!problem) problem = validate(stitched);
  if (problem) {
    if (const size_t lost = roll_back(edit); lost > 0) problem.message += lost_faces_note(lost);
    r.texture.clear();
    r.texture_reason.clear();
    return finish(ComponentResult::Status::Failed, std::move(problem));
  }
  commit(posed, site, split, deformed, stitched, instance, r);
  return finish(ComponentResult::Status::Fused, {});
}

Problem Fuser::Impl::pose_component(const Placement& pl, Posed& posed) {
  auto it = library.find(pl.component);
  if (it == library.end()) return unknown_component(pl.component);
  posed.entry = &it->second;
  if (posed.entry->rim.empty())
    return {Failure::NoSingleRim, "the library component has no single rim loop"};
  Attempt<ComponentPose> pose =
      pose_from_placement(pl, posed.entry->component.spec, {options.min_scale, options.max_scale});
  if (!pose) return pose.problem;
  posed.pose = *pose;
  for (int32_t v : posed.entry->rim)
    posed.rim3d.push_back(posed.pose.apply(posed.entry->component.mesh.positions[v]));
  return {};
}

// A bent component is made for an edge of the building, and a detector poses it some
// centimetres and degrees off: it is seated there, its rim moved rigidly onto the surface
// (closest points, then the rigid motion that best meets them, a few times: ICP). Its
// rim then lies on both faces, or locate says how far off it stayed.
void Fuser::Impl::seat_on_edge(Posed& posed) {
  const ComponentSpec& spec = posed.entry->component.spec;
  ComponentPose& pose = posed.pose;
  const double reach =
      4 * options.bent_rim_tolerance_share * std::min(spec.width * pose.kx, spec.height * pose.ky);
  for (int iteration = 0; iteration < 10; ++iteration) {
    std::vector<Vec3> from, to;
    for (const Vec3& q : posed.rim3d) {
      const auto [face, p] = closest(q, reach);
      if (face == SurfaceMesh::null_face()) continue;
      from.push_back(q);
      to.push_back(p);
    }
    if (from.size() < 3) return;
    const detail::RigidMotion m = detail::best_rigid_motion(from, to);
    double moved = 0;
    for (Vec3& q : posed.rim3d) {
      const Vec3 next = m.apply(q);
      moved = std::max(moved, distance(next, q));
      q = next;
    }
    pose.centre = m.apply(pose.centre);
    pose.right = m.rotate(pose.right);
    pose.up = m.rotate(pose.up);
    pose.normal = m.rotate(pose.normal);
    if (moved < 1e-4) return;
  }
}

// Steps 3-5, at the radii to try: the planned one, smaller ones (a patch reaching a
// saddle vertex, such as an inner corner under the roof, cannot be flattened without
// overlap), then larger.
Problem Fuser::Impl::fit_patch(const Posed& posed, Site& site, double base_radius, Fit& fit) {
  const std::array<double, 6> factors{1.0, 0.8, 0.68, 1.35, 1.8, 2.4};
  Problem last_problem;
  int releases = 0;
  for (size_t attempt = 0; attempt < factors.size(); ++attempt) {
    fit = Fit{};
    fit.radius = base_radius * factors[attempt];
    fit.patch = detail::select_patch(mesh, site.seed_face, site.seed_point, site.footprint.origin,
                                     fit.radius, &site.under_set);
    if (!fit.patch.is_planar) {
      last_problem = {Failure::PatchHasAHandle, "the patch around the component has a handle (" +
                                                    std::to_string(fit.patch.boundary_loops) +
                                                    " boundary loops)"};
      continue;
    }
    see_at_component_scale(posed, site, fit);
    // The rim crosses a crease of the wall when a stretch of it runs where the surface,
    // seen at the crease scale, turns away: the eaves across a window's top, a building
    // corner across its side. A window's own sill or a short clipped corner is a small
    // share of the rim; the validation after the stitch answers for what the strip does.
    // A bent component is made for such an edge.
    if (!posed.entry->bent && crosses_crease(posed.rim3d, *fit.crease, site.footprint.normal)) {
      return {Failure::CrossesASharpEdge, kCrossesCrease};
    }
    parameterize(posed, site, fit);
    embed(posed, site, draw_rim(posed, site, fit), fit);
    // A face under the component whose neighbour across an edge stays is released into
    // the patch and the step redone at the same radius: its removal would open a border
    // the component does not close.
    if (!fit.emb.problem && releases < 3 && release_orphans(site, fit)) {
      ++releases;
      --attempt;
      continue;
    }
    if (!fit.emb.problem) break;
    last_problem = fit.emb.problem;
  }
  if (!fit.patch.is_planar || fit.emb.problem || !fit.smooth) return last_problem;
  // Nothing removed may hold a component yet.
  for (const auto* faces : {&fit.emb.touched_faces, &fit.emb.inside_faces}) {
    for (int32_t f : *faces) {
      const int32_t g = mesh.group()[fit.patch.faces[f]];
      if (g != kNone && is_component_class(mesh.groups()[g].semantic)) return overlaps(g);
    }
  }
  return {};
}

// Whether face sample s is a reveal of the recess a component fills: behind the wall, and
// facing back towards the component's centre (a convex edge of the building - the eaves,
// a corner - faces away from it; a terrace or a wall rising in front lies in front).
bool is_reveal(const detail::Footprint& fp, const detail::FaceSample& s) {
  const Vec3 d = sub(s.centroid, fp.origin);
  const double towards_centre =
      dot(s.normal, fp.x) * dot(d, fp.x) + dot(s.normal, fp.y) * dot(d, fp.y);
  return towards_centre < 0 && fp.depth(s.centroid) < 0;
}

// The surface at the component's scale (surface_scale.hpp). The smoothed normals see the
// patch's faces in pieces of at most half the frames' disc, so a large face beside the
// rim (a roof of three triangles) is near it. The sharp-edge test sees the reveals of the
// recess the component fills as wall: they are what it replaces, not a crease (a detector
// sizes a window a few centimetres small, and its rim runs down the reveal). A flat
// component's frames are the normals of the wall's robust quadric over the patch: they
// follow a curved wall and a bulge, never the noise, and on a plane they are one frame,
// so u is the projection on the wall and has no twist to gather round the hole the faces
// under the component leave. A bent one's are the smoothed normals: no quadric spans the
// edge it is made for.
void Fuser::Impl::see_at_component_scale(const Posed& posed, const Site& site, Fit& fit) const {
  const detail::Footprint& fp = site.footprint;
  PatchGeometry& g = fit.patch.geometry;
  for (const Tri& t : g.triangles)
    fit.samples.push_back(
        detail::face_sample(g.positions[t[0]], g.positions[t[1]], g.positions[t[2]]));
  // Never below a few of the mesh's own edges: a disc that holds one or two faces is no
  // smoothing at all.
  const double edge = median_edge_length(g);
  const double frames_rho = std::max(options.frame_smoothing_share * fp.min_size, 3 * edge);
  const double crease_rho = std::max(options.crease_smoothing_share * fp.min_size, 3 * edge);
  std::vector<detail::FaceSample> pieces;
  for (const Tri& t : g.triangles)
    detail::add_face_samples(g.positions[t[0]], g.positions[t[1]], g.positions[t[2]],
                             0.5 * frames_rho, fp.origin, fit.radius + crease_rho, pieces);
  fit.smooth.emplace(pieces, frames_rho, fp.normal, kWallCos);
  if (!posed.entry->bent) {
    std::vector<detail::FaceSample> wall;
    for (const detail::FaceSample& s : pieces) {
      if (dot(s.normal, fp.normal) >= kWallCos) wall.push_back(s);
    }
    fit.wall = detail::fit_height_robust(wall, fp.origin, fp.x, fp.y, fp.normal);
    for (detail::FaceSample& s : pieces) {
      if (is_reveal(fp, s)) s.normal = fp.normal;
    }
  }
  fit.crease.emplace(pieces, crease_rho, fp.normal, kWallCos);
  g.normals.clear();
  for (const Vec3& p : g.positions)
    g.normals.push_back(fit.wall.ok ? fit.wall.normal_at(p) : fit.smooth->along(p));
  g.x_axis = posed.pose.right;
  // The seed: the patch vertex nearest the centre seen along the wall's normal. The faces
  // under the component are not in the patch (they go, whatever they are, and a dent's
  // reveals would only distort u), so around a component the patch is a ring and the
  // seed lies on its inner edge.
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t v = 0; v < g.positions.size(); ++v) {
    const Vec3& q = g.positions[v];
    const Vec2 at = fp.project(q);
    const double d = std::hypot(at[0], at[1]) + std::abs(fp.depth(q));
    if (d < nearest) {
      nearest = d;
      g.seed = static_cast<int32_t>(v);
    }
  }
  // A bent component's frame lies on no face: the seed's is the surface's there.
  g.seed_normal = posed.entry->bent ? fit.smooth->along(g.positions[g.seed]) : fp.normal;
}

// Step 4: u, the patch flattened by geodesic vectors (eqs. 2-5), or the ablation's
// projection on the rim's supporting plane.
void Fuser::Impl::parameterize(const Posed& posed, const Site& site, Fit& fit) const {
  const PatchGeometry& g = fit.patch.geometry;
  fit.plane_x = site.footprint.x;
  fit.plane_y = site.footprint.y;
  if (options.parameterization == FuseOptions::Parameterization::PlanarProjection ||
      (project_on_wall && !posed.entry->bent)) {
    const Vec3& o = g.positions[g.seed];
    for (const Vec3& q : g.positions)
      fit.u.push_back({dot(sub(q, o), fit.plane_x), dot(sub(q, o), fit.plane_y)});
    return;
  }
  ParameterizeOptions po;
  // The frames are smoothed (see the option). Over an edge a bent component spans, the
  // smoothed frames turn by up to 45 degrees from the faces: lengths are kept there.
  po.max_stretch = posed.entry->bent ? std::sqrt(2.0) : fit.wall.ok ? 1.05 : 1.1;
  fit.u = parameterize_geodesic_vectors(g, po);
}

// ∂q: the rim in the seed frame F_1 (the wall's plane), about the centre's place in u.
// The centre lies over the faces under the component, which are not in u: its place is
// where the patch vertices inside the rim put it, each by its own offset from the centre
// along the wall, averaged (on a curved wall the arc-against-chord errors of the two
// sides cancel, so the component wraps round the wall about its centre as u unrolls the
// surface; on a noisy wall one vertex's error is averaged).
std::vector<Vec2> Fuser::Impl::draw_rim(const Posed& posed, const Site& site, Fit& fit) const {
  if (posed.entry->bent) return rim_through_surface(posed, fit);
  const detail::Footprint& fp = site.footprint;
  const PatchGeometry& g = fit.patch.geometry;
  Vec2 centre_u{0, 0};
  size_t inside = 0;
  for (size_t v = 0; v < fit.u.size(); ++v) {
    const Vec3& q = g.positions[v];
    if (!std::isfinite(fit.u[v][0]) || !std::isfinite(fit.u[v][1]) || fp.signed_distance(q) >= 0)
      continue;
    const Vec2 along = fp.project(q);
    centre_u = {centre_u[0] + fit.u[v][0] - along[0], centre_u[1] + fit.u[v][1] - along[1]};
    ++inside;
  }
  if (inside == 0) {
    const Vec2 along = fp.project(g.positions[g.seed]);
    centre_u = {-along[0], -along[1]};
  } else {
    centre_u = {centre_u[0] / static_cast<double>(inside),
                centre_u[1] / static_cast<double>(inside)};
  }
  // The frame u is drawn in, as a plane through the wall (for the photo texture).
  fit.plane_origin = sub(fp.origin, add(scale(fp.x, centre_u[0]), scale(fp.y, centre_u[1])));
  std::vector<Vec2> rim2d;
  for (const Vec3& q : posed.rim3d) {
    const Vec2 along = fp.project(q);
    rim2d.push_back({centre_u[0] + along[0], centre_u[1] + along[1]});
  }
  return rim2d;
}

// A bent rim lies on two faces, not on one plane: each of its points goes where the
// patch's face nearest it puts it in u (barycentric there), so both faces unroll as u
// does. Points the patch has no face near stay NaN, and the embedding says so.
std::vector<Vec2> Fuser::Impl::rim_through_surface(const Posed& posed, const Fit& fit) const {
  const PatchGeometry& g = fit.patch.geometry;
  std::vector<Vec2> rim2d;
  for (const Vec3& q : posed.rim3d) {
    double best = std::numeric_limits<double>::infinity();
    Vec2 at{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
    for (const Tri& t : g.triangles) {
      const Vec3 &a = g.positions[t[0]], &b = g.positions[t[1]], &c = g.positions[t[2]];
      if (!std::isfinite(fit.u[t[0]][0]) || !std::isfinite(fit.u[t[1]][0]) ||
          !std::isfinite(fit.u[t[2]][0]))
        continue;
      // Cheap rejection: a corner farther than the best plus the triangle's longest edge.
      const double reach = std::max({distance(a, b), distance(b, c), distance(c, a)});
      if (distance(a, q) - reach > best) continue;
      const Vec3 p = closest_point_on_triangle(q, a, b, c);
      const double d = distance(p, q);
      if (d >= best) continue;
      best = d;
      const Vec3 w = barycentric3(p, a, b, c);
      at = {w[0] * fit.u[t[0]][0] + w[1] * fit.u[t[1]][0] + w[2] * fit.u[t[2]][0],
            w[0] * fit.u[t[0]][1] + w[1] * fit.u[t[1]][1] + w[2] * fit.u[t[2]][1]};
    }
    rim2d.push_back(at);
  }
  return rim2d;
}

// Step 5: ∂q inserted into the patch (embed.hpp). Step 7 may re-triangulate a face next
// to the rim unless it holds a component or turns away from the wall at the component's
// scale (a roof across the eaves, the next wall round a corner); only faces near the rim
// can be the strip's neighbours, the others are not asked.
void Fuser::Impl::embed(const Posed& posed, const Site& site, const std::vector<Vec2>& rim2d,
                        Fit& fit) const {
  for (const Vec2& q : rim2d) {
    if (!std::isfinite(q[0]) || !std::isfinite(q[1])) {
      fit.emb.problem = {Failure::RimLeavesThePatch, "the component's rim leaves the patch"};
      return;
    }
  }
  const detail::Footprint& fp = site.footprint;
  const detail::Patch& patch = fit.patch;
  std::vector<bool> holds_component(patch.faces.size());
  for (size_t f = 0; f < patch.faces.size(); ++f) {
    const int32_t g = mesh.group()[patch.faces[f]];
    holds_component[f] = g != kNone && is_component_class(mesh.groups()[g].semantic);
  }
  // Asked only of the neighbours of the faces the rim touches (a few hundred of 10^4).
  const auto remeshable = [&](int32_t f) {
    const Tri& t = patch.geometry.triangles[f];
    const auto& p = patch.geometry.positions;
    const double size = std::max(
        {norm(sub(p[t[1]], p[t[0]])), norm(sub(p[t[2]], p[t[1]])), norm(sub(p[t[0]], p[t[2]]))});
    const double near = 0.25 * fp.min_size + 2 * size;
    const Vec3& c = fit.samples[f].centroid;
    // (Over the edge a bent component spans, both faces turn from its frame by design.)
    return !holds_component[f] && std::abs(fp.signed_distance(c, near)) <= near &&
           (posed.entry->bent ||
            angle_deg(fit.crease->at(c), fp.normal) <= options.max_normal_angle_deg);
  };
  const auto budget =
      static_cast<size_t>(options.strip_face_budget *
                          static_cast<double>(posed.entry->component.mesh.triangles.size()));
  fit.emb = detail::embed_rim(patch.geometry, fit.u, patch.face_uv, rim2d, remeshable, budget,
                              options.embedding == FuseOptions::Embedding::Retriangulate
                                  ? detail::EmbedMode::Retriangulate
                                  : detail::EmbedMode::KeepOriginalEdges,
                              holds_component, posed.entry->corners);
  if (!fit.emb.problem && overlaps_untouched(patch, fit.emb))
    fit.emb.problem = {
        Failure::ParameterizationOverlaps,
        "the parameterization overlaps itself around the rim (a saddle vertex nearby)"};
}

// Faces under the component whose neighbour across an edge stays (the rim, drawn in u,
// passed inside that neighbour), and those near a rim edge with no strip face along it
// (the rim passed over the hole the faces under the component left: u is distorted there
// by more than the margin), come back into the patch. True when any did.
bool Fuser::Impl::release_orphans(Site& site, const Fit& fit) const {
  std::vector<FaceIndex> orphans = orphaned_under(site, fit.patch, fit.emb);
  for (FaceIndex f : under_near_bare_rim(site, fit.emb)) {
    if (std::find(orphans.begin(), orphans.end(), f) == orphans.end()) orphans.push_back(f);
  }
  for (FaceIndex f : orphans) {
    site.under_set.erase(f.idx());
    site.under.erase(std::find(site.under.begin(), site.under.end(), f));
  }
  return !orphans.empty();
}

// Rim noise: how far the embedded rim strays from the smooth (quadratic) surface that
// fits it best. Curvature fits; photogrammetric noise and bumps do not.
double Fuser::Impl::rim_noise(const Posed& posed, const Fit& fit) const {
  std::vector<Vec3> rim_points;
  for (int32_t v : fit.emb.rim)
    rim_points.push_back(fit.emb.positions[v]);
  const ComponentPose& pose = posed.pose;
  return detail::quadric_residual(rim_points, pose.centre, pose.right, pose.up, pose.normal);
}

// The rim, embedded where u put it, lies on the surface as it is: on a photogrammetric
// façade on its noise, on a spike a vertex of it caught, down the reveal of a recess the
// detector sized a little small. The component is seated on the wall instead - each rim
// point moved along the wall's normal onto the wall at the component's scale (a robust
// quadric through the ring outside the rim, which follows a curved wall and a bulge but
// not the noise, the spikes or the reveals; to within FuseOptions::seat_tolerance_share
// of it) - and the strip spans what lies between. The move is along the wall's normal, so
// the strip stays outside the rim.
void Fuser::Impl::seat_rim_on_wall(const Site& site, Fit& fit) const {
  const detail::Footprint& fp = site.footprint;
  const double band = 0.25 * fp.min_size;
  // The ring in pieces of at most half its width, so that a coarse mesh's few large faces
  // beside the rim weigh by the part of them that lies in it.
  const PatchGeometry& g = fit.patch.geometry;
  const double reach = 0.5 * std::hypot(fp.hi[0] - fp.lo[0], fp.hi[1] - fp.lo[1]) + band;
  std::vector<detail::FaceSample> pieces, ring;
  for (const Tri& t : g.triangles)
    detail::add_face_samples(g.positions[t[0]], g.positions[t[1]], g.positions[t[2]], 0.5 * band,
                             fp.origin, reach, pieces);
  for (const detail::FaceSample& s : pieces) {
    if (dot(s.normal, fp.normal) < kWallCos) continue;
    const double d = fp.signed_distance(s.centroid, 2 * band);
    if (d > 0 && d <= band) ring.push_back(s);
  }
  // The quadric, or the plane where the quadric bends away from the rim by more than the
  // depth envelope in front (a few samples on one side of a rim set its curvature
  // freely), or nothing where the plane does too.
  std::vector<Vec3>& positions = fit.emb.positions;
  const auto moves_within_reach = [&](const detail::HeightFit& wall) {
    if (!wall.ok) return false;
    for (int32_t v : fit.emb.rim) {
      if (distance(wall.onto(positions[v]), positions[v]) > fp.front) return false;
    }
    return true;
  };
  detail::HeightFit wall = detail::fit_height_robust(ring, fp.origin, fp.x, fp.y, fp.normal);
  if (!moves_within_reach(wall)) {
    wall = detail::fit_height_robust(ring, fp.origin, fp.x, fp.y, fp.normal, /*quadric=*/false);
    if (!moves_within_reach(wall)) return;
  }
  // Within the tolerance of the wall a rim point stays where it lies (the surface around
  // is kept exactly there); farther, it comes to the tolerance's edge.
  const double tolerance = options.seat_tolerance_share * fp.min_size;
  for (int32_t v : fit.emb.rim) {
    const Vec3 on_wall = wall.onto(positions[v]);
    const Vec3 off = sub(positions[v], on_wall);
    const double d = norm(off);
    if (d > tolerance) positions[v] = add(on_wall, scale(off, tolerance / d));
  }
  lower_strip_near_rim(site, wall, tolerance, fit);
}

// The strip within a twentieth of the component's size outside the rim stands no prouder
// of the seated wall than the rim does: a noise bump of 2-3 cm there leans into a window
// frame that rises straight from its rim. Only vertices the strip alone holds move (they
// are made anew by the stitch); one a face that stays holds keeps its place.
void Fuser::Impl::lower_strip_near_rim(const Site& site, const detail::HeightFit& wall,
                                       double tolerance, Fit& fit) const {
  const detail::Footprint& fp = site.footprint;
  const SurfaceMesh& sm = mesh.surface();
  std::unordered_set<uint32_t> going(site.under_set);
  for (const auto* faces : {&fit.emb.replaced_faces, &fit.emb.inside_faces}) {
    for (int32_t f : *faces)
      going.insert(fit.patch.faces[f].idx());
  }
  std::vector<bool> on_rim(fit.emb.positions.size(), false);
  for (int32_t v : fit.emb.rim)
    on_rim[v] = true;
  const double near = 0.05 * fp.min_size;
  for (size_t i = 0; i < fit.emb.positions.size(); ++i) {
    if (on_rim[i]) continue;
    Vec3& p = fit.emb.positions[i];
    const double sd = fp.signed_distance(p, 2 * near);
    if (sd < 0 || sd > near) continue;
    const Vec3 on_wall = wall.onto(p);
    const double above = dot(sub(p, on_wall), fp.normal);
    if (above <= tolerance) continue;
    if (const int32_t o = fit.emb.original[i]; o != kNone) {
      const VertexIndex v = fit.patch.vertices[o];
      bool all_going = true;
      for (FaceIndex f : CGAL::faces_around_target(sm.halfedge(v), sm))
        all_going = all_going && f != SurfaceMesh::null_face() && going.count(f.idx());
      if (!all_going) continue;  // a face that stays holds it: it keeps its place
    }
    p = add(on_wall, scale(fp.normal, tolerance));
  }
}

// Step 6. The rim's frames follow the wall at the component's scale (smoothed normals),
// or the component's own frame where the rim is noisy (Auto) or when asked.
std::string Fuser::Impl::deform(const Posed& posed, const Site& site, const Fit& fit,
                                const detail::SplitComponent& split, std::vector<Vec3>& out,
                                ComponentResult& r) const {
  const detail::Embedding& emb = fit.emb;
  std::vector<Vec3> rim_points;
  for (int32_t v : emb.rim)
    rim_points.push_back(emb.positions[v]);
  const ComponentPose& pose = posed.pose;
  const FuseOptions::Frames frames = forced_frames.value_or(options.frames);
  // A bent component's rim frames are its own at rest, not its normal turned: it keeps them.
  const bool component_frames = posed.entry->bent || frames == FuseOptions::Frames::Component ||
                                (frames == FuseOptions::Frames::Auto &&
                                 r.rim_noise > options.rim_noise_share * site.footprint.min_size);
  r.frames = component_frames ? "component" : "surface";
  DeformInput in;
  in.rest = split.posed.positions;
  in.triangles = split.faces;
  in.rim = split.rim_ids;
  in.rim_target = rim_points;
  if (!component_frames) {
    for (int32_t v : emb.rim)
      in.rim_rotation.push_back(minimal_rotation(pose.normal, fit.smooth->along(emb.positions[v])));
  }
  Result<DeformResult> deformed = deform_component(in);
  if (!deformed)
    return deformed.diagnostics.empty() ? std::string("?")
                                        : deformed.diagnostics.items()[0].message;
  out = std::move(deformed->positions);
  return {};
}

// The component's texture: the photo under it, or the library's (see photo_texture.hpp).
std::vector<FaceLook> Fuser::Impl::dress(const Placement& pl, LibraryEntry& entry, const Fit& fit,
                                         const detail::SplitComponent& split, ComponentResult& r) {
  const std::vector<Tri>& faces = split.faces;
  std::vector<FaceLook> looks(faces.size());
  const bool want_photo =
      pl.texture.empty() ? options.texture == FuseOptions::Texture::Photo : pl.texture == "photo";
  bool photo = false;
  if (want_photo && entry.bent) {
    r.texture_reason = "a bent component lies over an edge, not on one plane of the photo";
  } else if (want_photo) {
    // Each vertex at its projection on the seed's tangent plane, as ∂Q was drawn in u;
    // the rim's vertices where the embedding put them, so they match the strip exactly.
    const std::vector<Vec3>& positions = split.posed.positions;
    std::vector<Vec2> vertex_u(positions.size());
    for (size_t i = 0; i < positions.size(); ++i) {
      const Vec3 d = sub(positions[i], fit.plane_origin);
      vertex_u[i] = {dot(d, fit.plane_x), dot(d, fit.plane_y)};
    }
    for (size_t i = 0; i < fit.emb.rim.size(); ++i)
      vertex_u[split.rim_ids[i]] = fit.emb.plane[fit.emb.rim[i]];
    const detail::Patch& patch = fit.patch;
    std::vector<int32_t> textured_material(patch.faces.size(), kNone);
    for (size_t f = 0; f < patch.faces.size(); ++f) {
      const int32_t m = mesh.material()[patch.faces[f]];
      if (m != kNone &&
          (!mesh.materials()[m].texture.empty() || !mesh.materials()[m].texture_path.empty()))
        textured_material[f] = m;
    }
    const detail::PhotoTexture pt = detail::photo_texture(
        {&patch.geometry.triangles, &fit.u, &patch.face_uv, &textured_material}, vertex_u, faces);
    if (pt.problem.empty()) {
      photo = true;
      for (size_t j = 0; j < faces.size(); ++j)
        looks[j] = {pt.material[j], pt.uv[j]};
    } else {
      r.texture_reason = pt.problem;
    }
  }
  if (!photo) {
    for (size_t j = 0; j < faces.size(); ++j)
      looks[j] = library_look(entry, split.face_source[j], faces[j], split.rim_place);
  }
  r.texture = photo ? "photo" : "library";
  return looks;
}

// Step 8: the strip's faces, those inside the rim and those under the component go; the
// strip and the component come. Every change is recorded in `edit`, so it can be undone.
Problem Fuser::Impl::stitch(const Posed& posed, const Site& site, const Fit& fit,
                            const detail::SplitComponent& split, const std::vector<Vec3>& deformed,
                            const std::vector<FaceLook>& looks, int instance, Stitched& out) {
  SurfaceMesh& sm = mesh.surface();
  const detail::Embedding& emb = fit.emb;
  const detail::Patch& patch = fit.patch;
  // The strip's faces first (the strip's triangles name them by position in this list),
  // then the faces inside the rim and those under the component.
  std::vector<FaceIndex> going;
  for (int32_t f : emb.replaced_faces)
    going.push_back(patch.faces[f]);
  for (int32_t f : emb.inside_faces)
    going.push_back(patch.faces[f]);
  for (FaceIndex f : site.under) {
    if (std::find(going.begin(), going.end(), f) == going.end()) going.push_back(f);
  }
  // The border as it was around the edit, so a new border edge anywhere shows (the faces
  // under the component must be enclosed by the rim, or their removal opens one).
  for (FaceIndex face : going) {
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(face), sm)) {
      for (HalfedgeIndex g : CGAL::halfedges_around_target(h, sm)) {
        for (HalfedgeIndex b : {g, sm.opposite(g)}) {
          if (sm.is_border(b))
            out.border_before.insert({sm.point(sm.source(b)), sm.point(sm.target(b))});
        }
      }
    }
  }
  std::vector<Removed>& removed = edit.removed;
  for (FaceIndex face : going) {
    Removed rec{};
    int k = 0;
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(face), sm)) {
      rec.v[k] = sm.target(h);
      rec.p[k] = sm.point(sm.target(h));
      rec.uv[k++] = mesh.uv()[h];
      out.touched_vertices.emplace(sm.target(h).idx(), sm.point(sm.target(h)));
    }
    rec.material = mesh.material()[face];
    rec.group = mesh.group()[face];
    removed.push_back(rec);
    CGAL::Euler::remove_face(sm.halfedge(face), sm);
  }
  std::vector<VertexIndex> strip_vertex(emb.positions.size(), SurfaceMesh::null_vertex());
  for (size_t i = 0; i < emb.positions.size(); ++i) {
    if (emb.original[i] != kNone) {
      const VertexIndex v = patch.vertices[emb.original[i]];
      if (!sm.is_removed(v)) strip_vertex[i] = v;  // Euler::remove_face drops isolated ones
    }
  }
  auto strip_handle = [&](int32_t i) {
    if (strip_vertex[i] == SurfaceMesh::null_vertex()) {
      strip_vertex[i] = sm.add_vertex(to_point(emb.positions[i]));
      edit.new_vertices.push_back(strip_vertex[i]);
    }
    return strip_vertex[i];
  };
  auto add = [&](VertexIndex a, VertexIndex b, VertexIndex c) {
    const FaceIndex f = sm.add_face(a, b, c);
    if (f != SurfaceMesh::null_face()) edit.new_faces.push_back(f);
    return f;
  };
  const Problem refused{Failure::NonManifoldResult,
                        "validation: the mesh refused a face (non-manifold result)"};
  for (size_t s = 0; s < emb.strip.size(); ++s) {
    const Tri& t = emb.strip[s];
    const FaceIndex f = add(strip_handle(t[0]), strip_handle(t[1]), strip_handle(t[2]));
    if (f == SurfaceMesh::null_face()) return refused;
    const Removed& rec =
        removed[std::find(emb.replaced_faces.begin(), emb.replaced_faces.end(), emb.strip_face[s]) -
                emb.replaced_faces.begin()];
    mesh.material()[f] = rec.material;
    mesh.group()[f] = rec.group;
    set_corner_uv(mesh, f, {strip_vertex[t[0]], strip_vertex[t[1]], strip_vertex[t[2]]},
                  emb.strip_uv[s]);
  }
  const int32_t group = group_for(posed.entry->component.spec.semantic, instance);
  out.comp_vertex.assign(split.posed.positions.size(), SurfaceMesh::null_vertex());
  for (size_t i = 0; i < emb.rim.size(); ++i)
    out.comp_vertex[split.rim_ids[i]] = strip_handle(emb.rim[i]);
  for (size_t i = 0; i < split.posed.positions.size(); ++i) {
    if (out.comp_vertex[i] != SurfaceMesh::null_vertex()) continue;
    out.comp_vertex[i] = sm.add_vertex(to_point(deformed[i]));
    edit.new_vertices.push_back(out.comp_vertex[i]);
  }
  for (size_t j = 0; j < split.faces.size(); ++j) {
    const Tri& t = split.faces[j];
    const std::array<VertexIndex, 3> v{out.comp_vertex[t[0]], out.comp_vertex[t[1]],
                                       out.comp_vertex[t[2]]};
    const FaceIndex f = add(v[0], v[1], v[2]);
    if (f == SurfaceMesh::null_face()) return refused;
    mesh.group()[f] = group;
    mesh.material()[f] = looks[j].material;
    set_corner_uv(mesh, f, v, looks[j].uv);
  }
  return {};
}

// The stitched edit must leave no new border edge anywhere around it (the rim closed on
// both sides, what was under the component enclosed by the rim), no self-intersection
// of the new faces with each other or their neighbours, and cut nothing of the building.
Problem Fuser::Impl::validate(const Stitched& stitched) {
  SurfaceMesh& sm = mesh.surface();
  const std::vector<FaceIndex>& new_faces = edit.new_faces;
  // Compared by position: a border vertex whose faces were all replaced was dropped by
  // the removal and added again, under a new index.
  std::vector<VertexIndex> around;
  for (const auto& [vi, p] : stitched.touched_vertices) {
    if (!sm.is_removed(VertexIndex(vi))) around.push_back(VertexIndex(vi));
  }
  around.insert(around.end(), edit.new_vertices.begin(), edit.new_vertices.end());
  for (const VertexIndex v : around) {
    if (sm.is_removed(v) || sm.halfedge(v) == SurfaceMesh::null_halfedge()) continue;
    for (HalfedgeIndex g : CGAL::halfedges_around_target(sm.halfedge(v), sm)) {
      for (HalfedgeIndex b : {g, sm.opposite(g)}) {
        if (sm.is_border(b) &&
            !stitched.border_before.count({sm.point(sm.source(b)), sm.point(sm.target(b))}))
          return {Failure::OpensABorder,
                  "validation: the fused patch would open a new border edge"};
      }
    }
  }
  // No self-intersection, and nothing collides: the new faces against the whole
  // building, not only the faces around them (a balcony's slab reaching the wall across
  // a courtyard, two components at a building's corner, a door sill through the terrain).
  if (const std::optional<Cut> cut = first_cut(new_faces)) {
    if (cut->around)
      return {Failure::IntersectsTheMesh,
              "validation: the fused patch intersects itself or the surface around it"};
    return {Failure::CutsTheBuilding, "validation: the component cuts " + cut->hit};
  }
  return {};
}

// The edit stays: its faces join the search grid; the result gets its numbers and k(Q),
// the deformed component against its posed library shape (the rim's split points at
// their places on the posed rim).
void Fuser::Impl::commit(const Posed& posed, const Site& site, const detail::SplitComponent& split,
                         const std::vector<Vec3>& deformed, const Stitched& stitched, int instance,
                         ComponentResult& r) {
  const SurfaceMesh& sm = mesh.surface();
  for (FaceIndex f : edit.new_faces)
    remember_added(f);
  r.faces_removed = edit.removed.size();
  r.faces_added = edit.new_faces.size();
  r.quality = patch_quality(edit.new_faces);
  edit.clear();
  r.group = group_name(posed.entry->component.spec.semantic, instance);
  const std::vector<Vec3>& rest = split.posed.positions;
  for (size_t i = 0; i < rest.size(); ++i) {
    const VertexIndex v = stitched.comp_vertex[i];
    const Vec3 at = v == SurfaceMesh::null_vertex() ? deformed[i] : to_vec(sm.point(v));
    r.shape_deviation = std::max(r.shape_deviation, norm(sub(at, rest[i])));
  }
  r.intact = r.shape_deviation <= options.intact_share * site.footprint.min_size;
  r.component_faces = split.faces.size();
}

}  // namespace semanticmesh::fusion
