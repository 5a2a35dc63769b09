#include "semanticmesh/fusion/fuser.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/intersections.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>
#include <unordered_set>

#include "embed.hpp"
#include "footprint.hpp"
#include "patch.hpp"
#include "photo_texture.hpp"
#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/deform.hpp"
#include "semanticmesh/fusion/pose.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "surface_scale.hpp"

namespace semanticmesh::fusion {
namespace {

// Triangles are copied into the tree: faces removed by later fusions must not be read
// through the mesh (a face-graph primitive would follow their dead halfedges).
using TriangleList = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleList::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr double kPi = 3.141592653589793;
// Faces turned more than 60 degrees from the wall (ground, roof, the next wall round a
// corner) are left out of the frames' smoothing; the sharp-edge test sees them all.
constexpr double kWallCos = 0.5;

double angle_deg(const Vec3& a, const Vec3& b) {
  return std::acos(std::clamp(dot(a, b) / (norm(a) * norm(b)), -1.0, 1.0)) * 180 / kPi;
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
};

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

double median_edge_length(const PatchGeometry& g) {
  std::vector<double> len;
  for (const Tri& t : g.triangles) {
    for (int k = 0; k < 3; ++k)
      len.push_back(norm(sub(g.positions[t[(k + 1) % 3]], g.positions[t[k]])));
  }
  if (len.empty()) return 0;
  std::nth_element(len.begin(), len.begin() + static_cast<long>(len.size() / 2), len.end());
  return len[len.size() / 2];
}

bool is_component_class(SemanticClass c) {
  return c == SemanticClass::Window || c == SemanticClass::Door ||
         c == SemanticClass::BuildingInstallation;
}

}  // namespace

const char* status_name(ComponentResult::Status s) {
  switch (s) {
    case ComponentResult::Status::Fused:
      return "fused";
    case ComponentResult::Status::Rejected:
      return "rejected";
    case ComponentResult::Status::Failed:
      return "failed";
  }
  return "";
}

struct Fuser::Impl {
  Mesh& mesh;
  FuseOptions options;
  std::optional<FuseOptions::Frames> forced_frames;  // set while retrying with the other frames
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
    for (FaceIndex f : sm.faces()) {
      const HalfedgeIndex h = sm.halfedge(f);
      triangles.emplace_back(sm.point(sm.source(h)), sm.point(sm.target(h)),
                             sm.point(sm.target(sm.next(h))));
      triangle_face.push_back(f);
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

  // Faces added since the tree was built, bucketed in a grid of 2 m cells: the seed search
  // looks at the cells near the point only, so its cost does not grow with the number of
  // components fused before.
  static constexpr double kCell = 2.0;
  std::unordered_map<uint64_t, std::vector<FaceIndex>> added_cells;

  static uint64_t cell_key(int64_t x, int64_t y, int64_t z) { return detail::cell_key(x, y, z); }
  static int64_t cell_of(double v) { return static_cast<int64_t>(std::floor(v / kCell)); }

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
    std::set<uint32_t> seen;
    for (int64_t x = cell_of(box.xmin()); x <= cell_of(box.xmax()); ++x) {
      for (int64_t y = cell_of(box.ymin()); y <= cell_of(box.ymax()); ++y) {
        for (int64_t z = cell_of(box.zmin()); z <= cell_of(box.zmax()); ++z) {
          const auto it = added_cells.find(cell_key(x, y, z));
          if (it == added_cells.end()) continue;
          for (FaceIndex f : it->second) {
            if (!sm.is_removed(f) && seen.insert(f.idx()).second) visit(f);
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
    const auto start = std::chrono::steady_clock::now();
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
    r.status = ComponentResult::Status::Failed;
    r.reason = "internal error while fusing: " + what + "; the component was rolled back";
    try {
      if (const size_t lost = roll_back(edit); lost > 0) r.reason += lost_faces_note(lost);
    } catch (const std::exception& e) {
      r.reason += std::string("; internal error: the rollback failed too: ") + e.what();
      edit.clear();
    }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }

  // What part of the building one of `fresh` faces cuts through, among the faces that
  // share no vertex with it (the ones that do were checked with exact predicates around
  // the patch): "window_0012 (fused before)", "the surface", or empty when none.
  // Candidates come from the search tree (original faces) and the grid of added ones.
  std::string collision(const std::vector<FaceIndex>& fresh) {
    const SurfaceMesh& sm = mesh.surface();
    const std::unordered_set<uint32_t> mine = [&] {
      std::unordered_set<uint32_t> s;
      for (FaceIndex f : fresh)
        s.insert(f.idx());
      return s;
    }();
    for (FaceIndex f : fresh) {
      const HalfedgeIndex h = sm.halfedge(f);
      const std::array<VertexIndex, 3> v{sm.source(h), sm.target(h), sm.target(sm.next(h))};
      const Kernel::Triangle_3 tri(sm.point(v[0]), sm.point(v[1]), sm.point(v[2]));
      if (tri.is_degenerate()) continue;
      for (FaceIndex g : faces_in_box(tri.bbox())) {
        if (mine.count(g.idx())) continue;
        bool shares = false;
        for (VertexIndex w : CGAL::vertices_around_face(sm.halfedge(g), sm))
          shares = shares || w == v[0] || w == v[1] || w == v[2];
        if (shares) continue;
        const auto c = corners_of(g);
        const Kernel::Triangle_3 other(to_point(c[0]), to_point(c[1]), to_point(c[2]));
        if (other.is_degenerate() || !CGAL::do_intersect(tri, other)) continue;
        const int32_t grp = mesh.group()[g];
        if (grp != kNone && is_component_class(mesh.groups()[grp].semantic))
          return mesh.groups()[grp].name + " (fused before)";
        return "the surface";
      }
    }
    return {};
  }

  // Whether the closed polyline `rim` runs, for more than options.max_crease_share of
  // its length, where the surface (normals seen at the crease scale) turns more than
  // max_normal_angle_deg from the wall's normal.
  bool crosses_crease(const std::vector<Vec3>& rim, const detail::SmoothedNormals& crease,
                      const Vec3& wall) const {
    double turned = 0, perimeter = 0;
    for (size_t i = 0; i < rim.size(); ++i) {
      const Vec3& a = rim[i];
      const Vec3& b = rim[(i + 1) % rim.size()];
      const double len = norm(sub(b, a));
      const bool ta = angle_deg(crease.at(a), wall) > options.max_normal_angle_deg;
      const bool tb = angle_deg(crease.at(b), wall) > options.max_normal_angle_deg;
      perimeter += len;
      turned += len * (ta && tb ? 1.0 : ta || tb ? 0.5 : 0.0);
    }
    return perimeter > 0 && turned > options.max_crease_share * perimeter;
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

  // Step 2 at the component's scale: fills `site` or says why the placement has no
  // place on the wall. `near_face` / `near_point`: the surface nearest the centre.
  std::string locate(const ComponentPose& pose, const LibraryEntry& entry,
                     const std::vector<Vec3>& rim3d, FaceIndex near_face, const Vec3& near_point,
                     Site& site) {
    // How far the posed component reaches behind its rim.
    double reach_back = 0;
    for (const Vec3& q : entry.component.mesh.positions) {
      reach_back = std::max(reach_back, -q[2] * pose.kz);
    }
    // First on the placement's own plane: the ring the rim lies in, a band of a quarter
    // of the component's smaller side either side of the rim.
    detail::Footprint fp = detail::make_footprint(rim3d, pose.centre, pose.right, pose.centre,
                                                  pose.normal, reach_back);
    if (!(fp.min_size > 0)) return "the component's rim has no extent on the wall";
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
    const detail::PlaneFit fit = detail::fit_plane_robust(ring, pose.normal);
    if (!fit.ok) return "off the facade: no surface around the component's rim";
    if (dot(fit.normal, pose.normal) <= 0) return "the normal points into the building";
    if (const double a = angle_deg(fit.normal, pose.normal); a > options.max_normal_angle_deg) {
      return "the placement's normal is " + format_double(a) +
             " degrees off the wall's under the rim (at most " +
             format_double(options.max_normal_angle_deg) + ")";
    }
    site.footprint =
        detail::make_footprint(rim3d, pose.centre, pose.right, fit.origin, fit.normal, reach_back);
    const detail::Footprint& wall = site.footprint;
    // The faces under the component; the seed: the nearest face of the ring that is not.
    const double margin = detail::under_margin(wall);
    double best = std::numeric_limits<double>::infinity();
    site.seed_face = SurfaceMesh::null_face();
    for (FaceIndex f : candidates) {
      const auto c = corners_of(f);
      if (!detail::under_footprint(wall, c[0], c[1], c[2], margin)) continue;
      const int32_t g = mesh.group()[f];
      if (g != kNone && is_component_class(mesh.groups()[g].semantic))
        return "overlaps " + mesh.groups()[g].name + ", fused before";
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
        return "the surface under the component does not reach beyond its rim";
      site.seed_face = near_face;
      site.seed_point = near_point;
    }
    return {};
  }

  ComponentResult fuse(const Placement& pl, int instance);
};

Fuser::Fuser(Mesh& mesh, std::vector<Component> library, FuseOptions options)
    : impl_(std::make_unique<Impl>(mesh, std::move(library), options)) {}
Fuser::~Fuser() = default;

ComponentResult Fuser::fuse(const Placement& placement, int instance) {
  ComponentResult r = impl_->fuse_contained(placement, instance);
  // With Auto frames, a patch that intersects the surface around it is tried once more
  // with the other frames: on a bulging façade the rigid component frame often clears
  // the bulge where the surface frames bend the component into it (and vice versa).
  if (impl_->options.frames == FuseOptions::Frames::Auto &&
      r.status == ComponentResult::Status::Failed &&
      r.reason.find("intersects") != std::string::npos) {
    impl_->forced_frames =
        r.frames == "surface" ? FuseOptions::Frames::Component : FuseOptions::Frames::Surface;
    ComponentResult second = impl_->fuse_contained(placement, instance);
    impl_->forced_frames.reset();
    if (second.status == ComponentResult::Status::Fused) {
      second.seconds += r.seconds;
      return second;
    }
  }
  return r;
}

double Fuser::distance_to_surface(const Vec3& point, double reach) {
  const auto [face, p] = impl_->closest(point, reach);
  return face == SurfaceMesh::null_face() ? std::numeric_limits<double>::infinity()
                                          : norm(sub(p, point));
}

ComponentResult Fuser::Impl::fuse(const Placement& pl, int instance) {
  const auto start = std::chrono::steady_clock::now();
  ComponentResult r;
  r.id = pl.id;
  r.component = pl.component;
  auto reject = [&](std::string why) {
    r.status = ComponentResult::Status::Rejected;
    r.reason = std::move(why);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  };

  // Step 1: the pose.
  step("pose");
  auto it = library.find(pl.component);
  if (it == library.end())
    return reject("unknown component '" + pl.component + "' (not in the library)");
  LibraryEntry& entry = it->second;
  if (entry.rim.empty()) return reject("the library component has no single rim loop");
  const ComponentSpec& spec = entry.component.spec;
  Result<ComponentPose> posed =
      pose_from_placement(pl, spec, {options.min_scale, options.max_scale});
  if (!posed) return reject(posed.diagnostics.items().front().message);
  const ComponentPose& pose = *posed;

  // Step 2: where the component meets the wall, judged at its scale: the rim's
  step("locate");
  // supporting plane (a robust fit over the ring the rim lies in), the faces under the
  // component (removed whatever they are), and the seed the patch grows from.
  const auto [near_face, near_point] = closest(pose.centre, options.max_seed_distance);
  if (near_face == SurfaceMesh::null_face()) {
    return reject("off the facade: no surface within " + format_double(options.max_seed_distance) +
                  " m of the placement's centre");
  }
  SurfaceMesh& sm = mesh.surface();
  if (const int32_t g = mesh.group()[near_face];
      g != kNone && is_component_class(mesh.groups()[g].semantic)) {
    return reject("overlaps " + mesh.groups()[g].name + ", fused before");
  }
  const double half_diagonal = 0.5 * std::hypot(pl.width, pl.height);
  double radius = options.radius_factor * half_diagonal;
  r.patch_radius = radius;
  std::vector<Vec3> rim3d;
  for (int32_t v : entry.rim)
    rim3d.push_back(pose.apply(entry.component.mesh.positions[v]));
  Site site;
  if (std::string problem = locate(pose, entry, rim3d, near_face, near_point, site);
      !problem.empty())
    return reject(problem);
  const detail::Footprint& fp = site.footprint;

  // Steps 3-5: patch, parameterization, embedding; the patch grows until it holds the rim.
  step("patch");
  detail::Patch patch;
  detail::Embedding emb;
  std::vector<Vec2> u;
  std::optional<detail::SmoothedNormals> smooth, crease;           // frames; the sharp-edge test
  Vec3 plane_origin{0, 0, 0}, plane_x{1, 0, 0}, plane_y{0, 1, 0};  // the seed frame of u
  std::string last_problem;
  // Radii to try: the planned one, smaller ones (a patch reaching a saddle vertex, such as
  // an inner corner under the roof, cannot be flattened without overlap), then larger.
  const double base_radius = radius;
  const std::array<double, 6> factors{1.0, 0.8, 0.68, 1.35, 1.8, 2.4};
  int releases = 0;
  for (size_t attempt = 0; attempt < factors.size(); ++attempt) {
    radius = base_radius * factors[attempt];
    patch = detail::select_patch(mesh, site.seed_face, site.seed_point, fp.origin, radius,
                                 &site.under_set);
    if (!patch.is_planar) {
      last_problem = "the patch around the component has a handle (" +
                     std::to_string(patch.boundary_loops) + " boundary loops)";
      continue;
    }
    // Frames at the component's scale: every vertex's from the normals smoothed over a
    // disc of a sixth of the component's smaller side, the seed's the ring's plane.
    std::vector<detail::FaceSample> samples;
    for (const Tri& t : patch.geometry.triangles) {
      const auto& p = patch.geometry.positions;
      samples.push_back(detail::face_sample(p[t[0]], p[t[1]], p[t[2]]));
    }
    // Never below a few of the mesh's own edges: a disc that holds one or two faces is
    // no smoothing at all, and frames that turn from face to face accumulate a twist in
    // the transport of eq. 4 (the rim would land centimetres off on a coarse mesh).
    const double edge = median_edge_length(patch.geometry);
    smooth.emplace(samples, std::max(options.frame_smoothing_share * fp.min_size, 3 * edge),
                   fp.normal, kWallCos);
    crease.emplace(samples, std::max(options.crease_smoothing_share * fp.min_size, 3 * edge),
                   fp.normal, kWallCos);
    // The rim crosses a crease of the wall when a stretch of it runs where the surface,
    // seen at the crease scale, turns away: the eaves across a window's top, a building
    // corner across its side. A window's own sill or a short clipped corner is a small
    // share of the rim; the validation after the stitch answers for what the strip does.
    if (crosses_crease(rim3d, *crease, fp.normal))
      return reject("the rim crosses a sharp edge (a roof edge or a building corner)");

    patch.geometry.normals.clear();
    for (const Vec3& p : patch.geometry.positions)
      patch.geometry.normals.push_back(smooth->along(p));
    patch.geometry.seed_normal = fp.normal;
    patch.geometry.x_axis = pose.right;
    // The seed: the patch vertex nearest the centre seen along the wall's normal. The
    // faces under the component are not in the patch (they go, whatever they are, and a
    // dent's reveals would only distort u), so around a component the patch is a ring
    // and the seed lies on its inner edge.
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t v = 0; v < patch.geometry.positions.size(); ++v) {
      const Vec3& q = patch.geometry.positions[v];
      const Vec2 at = fp.project(q);
      const double d = std::hypot(at[0], at[1]) + std::abs(fp.depth(q));
      if (d < nearest) {
        nearest = d;
        patch.geometry.seed = static_cast<int32_t>(v);
      }
    }
    plane_origin = patch.geometry.positions[patch.geometry.seed];
    plane_x = fp.x;
    plane_y = fp.y;
    if (options.parameterization == FuseOptions::Parameterization::PlanarProjection) {
      // The ablation: the patch projected on the rim's supporting plane.
      u.clear();
      for (const Vec3& q : patch.geometry.positions)
        u.push_back({dot(sub(q, plane_origin), plane_x), dot(sub(q, plane_origin), plane_y)});
    } else {
      ParameterizeOptions po;
      po.max_stretch = 1.1;  // the frames are smoothed (see the option)
      u = parameterize_geodesic_vectors(patch.geometry, po);
    }
    // ∂q: the rim in the seed frame F_1 (the wall's plane), about the centre's place in
    // u. The centre lies over the faces under the component, which are not in u: its
    // place is where the patch vertices inside the rim put it, each by its own offset
    // from the centre along the wall, averaged (on a curved wall the arc-against-chord
    // errors of the two sides cancel, so the component wraps round the wall about its
    // centre as u unrolls the surface; on a noisy wall one vertex's error is averaged).
    Vec2 centre_u{0, 0};
    size_t inside = 0;
    for (size_t v = 0; v < u.size(); ++v) {
      const Vec3& q = patch.geometry.positions[v];
      if (!std::isfinite(u[v][0]) || !std::isfinite(u[v][1]) || fp.signed_distance(q) >= 0)
        continue;
      const Vec2 along = fp.project(q);
      centre_u = {centre_u[0] + u[v][0] - along[0], centre_u[1] + u[v][1] - along[1]};
      ++inside;
    }
    if (inside == 0) {
      const Vec2 along = fp.project(plane_origin);
      centre_u = {-along[0], -along[1]};
    } else {
      centre_u = {centre_u[0] / static_cast<double>(inside),
                  centre_u[1] / static_cast<double>(inside)};
    }
    // The frame u is drawn in, as a plane through the wall (for the photo texture).
    plane_origin = sub(fp.origin, add(scale(fp.x, centre_u[0]), scale(fp.y, centre_u[1])));
    std::vector<Vec2> rim2d;
    for (const Vec3& q : rim3d) {
      const Vec2 along = fp.project(q);
      rim2d.push_back({centre_u[0] + along[0], centre_u[1] + along[1]});
    }
    // Step 7 may re-triangulate a face next to the rim unless it holds a component or
    // turns away from the wall at the component's scale (a roof across the eaves, the
    // next wall round a corner).
    // Only faces near the rim can be the strip's neighbours: the others are not asked.
    std::vector<bool> remeshable(patch.faces.size()), holds_component(patch.faces.size());
    for (size_t f = 0; f < patch.faces.size(); ++f) {
      const int32_t g = mesh.group()[patch.faces[f]];
      holds_component[f] = g != kNone && is_component_class(mesh.groups()[g].semantic);
      const Tri& t = patch.geometry.triangles[f];
      const auto& p = patch.geometry.positions;
      const double size = std::max(
          {norm(sub(p[t[1]], p[t[0]])), norm(sub(p[t[2]], p[t[1]])), norm(sub(p[t[0]], p[t[2]]))});
      const double near = 0.25 * fp.min_size + 2 * size;
      remeshable[f] =
          !holds_component[f] && std::abs(fp.signed_distance(samples[f].centroid, near)) <= near &&
          angle_deg(crease->at(samples[f].centroid), fp.normal) <= options.max_normal_angle_deg;
    }
    const auto budget = static_cast<size_t>(
        options.strip_face_budget * static_cast<double>(entry.component.mesh.triangles.size()));
    emb = detail::embed_rim(patch.geometry, u, patch.face_uv, rim2d, remeshable, budget,
                            options.embedding == FuseOptions::Embedding::Retriangulate
                                ? detail::EmbedMode::Retriangulate
                                : detail::EmbedMode::KeepOriginalEdges,
                            holds_component);
    r.patch_radius = radius;
    if (emb.problem.empty() && overlaps_untouched(patch, emb)) {
      emb.problem = "the parameterization overlaps itself around the rim (a saddle vertex nearby)";
    }
    // A face under the component whose neighbour across an edge stays (the rim, drawn in
    // u, passed inside that neighbour) is released into the patch and the step redone:
    // its removal would open a border the component does not close.
    if (emb.problem.empty() && releases < 3) {
      std::vector<FaceIndex> orphans = orphaned_under(site, patch, emb);
      // Likewise where a rim edge has no strip face along it: the rim, drawn in u, passed
      // over the hole the faces under the component left (u is distorted there by more
      // than the margin); the faces under it near that edge come back into the patch.
      for (FaceIndex f : under_near_bare_rim(site, emb)) {
        if (std::find(orphans.begin(), orphans.end(), f) == orphans.end()) orphans.push_back(f);
      }
      if (!orphans.empty()) {
        for (FaceIndex f : orphans) {
          site.under_set.erase(f.idx());
          site.under.erase(std::find(site.under.begin(), site.under.end(), f));
        }
        ++releases;
        --attempt;  // the same radius again
        continue;
      }
    }
    if (emb.problem.empty()) break;
    last_problem = emb.problem;
  }
  if (!patch.is_planar || !emb.problem.empty() || !smooth) return reject(last_problem);

  // Nothing removed may hold a component yet; the surface the rim meets must be the
  // wall's at the component's scale, not turn round a roof edge or a building corner.
  for (const auto* faces : {&emb.touched_faces, &emb.inside_faces}) {
    for (int32_t f : *faces) {
      const int32_t g = mesh.group()[patch.faces[f]];
      if (g != kNone && is_component_class(mesh.groups()[g].semantic))
        return reject("overlaps " + mesh.groups()[g].name + ", fused before");
    }
  }
  step("split rim");
  // Step 5 (end): split the component's rim edges where ∂q met patch edges, so the two
  // rims match vertex to vertex.
  MeshSoup comp = entry.component.mesh;
  for (Vec3& q : comp.positions)
    q = pose.apply(q);
  const size_t n_rim = entry.rim.size();
  std::vector<int32_t> rim_ids(emb.rim.size());  // component vertex of each embedded rim vertex
  std::map<std::pair<int32_t, int32_t>, std::vector<int32_t>> inserted;  // rim edge -> new vertices
  std::map<int32_t, double> rim_place;  // rim points moved or inserted -> their place on ∂Q
  // Each embedded rim point is either a vertex of ∂q (which may have slid along its side,
  // and then takes its rest position there too, so a flat wall keeps the component rigid)
  // or a new point between two of them.
  std::vector<int32_t> vertex_of_entry(emb.rim.size(), kNone);
  for (size_t k = 0; k < n_rim; ++k) {
    if (emb.rim_vertex_entry[k] == kNone) return reject("a rim vertex was lost in the embedding");
    vertex_of_entry[emb.rim_vertex_entry[k]] = static_cast<int32_t>(k);
  }
  std::vector<Vec3> posed_rim;
  for (int32_t v : entry.rim)
    posed_rim.push_back(comp.positions[v]);
  auto along = [&](double place) {
    const auto k = static_cast<size_t>(std::floor(place));
    const double t = place - static_cast<double>(k);
    const Vec3 &a = posed_rim[k % n_rim], &b = posed_rim[(k + 1) % n_rim];
    return Vec3{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
  };
  size_t last_k = 0;
  for (size_t i = 0; i < emb.rim.size(); ++i) {
    if (vertex_of_entry[i] != kNone) {
      last_k = static_cast<size_t>(vertex_of_entry[i]);
      rim_ids[i] = entry.rim[last_k];
      comp.positions[entry.rim[last_k]] = along(emb.rim_vertex_place[last_k]);
      if (emb.rim_vertex_place[last_k] != static_cast<double>(last_k))
        rim_place[rim_ids[i]] = emb.rim_vertex_place[last_k];
      continue;
    }
    comp.positions.push_back(along(emb.rim_param[i]));
    rim_ids[i] = static_cast<int32_t>(comp.positions.size() - 1);
    inserted[{entry.rim[last_k], entry.rim[(last_k + 1) % n_rim]}].push_back(rim_ids[i]);
    rim_place[rim_ids[i]] = emb.rim_param[i];
  }
  // Split the component faces on the rim edges that received new vertices. A face with
  // one such edge is fanned from its opposite corner; a face with two or three (a coarse
  // door, a panel whose rim is its four corners) is fanned from a new vertex at its
  // centroid, which the deformation then moves like any interior vertex.
  std::vector<Tri> comp_faces;
  std::vector<int32_t> comp_face_source;  // the library face each one comes from
  for (const Tri& t : comp.triangles) {
    const auto source = static_cast<int32_t>(&t - comp.triangles.data());
    // The face's outline in its own order, with the points inserted on its rim edges
    // (the rim runs against its faces: the face's edge a -> b is the rim's b -> a).
    std::vector<int32_t> outline;
    std::array<bool, 3> split{};
    for (int i = 0; i < 3; ++i) {
      const int32_t a = t[i], b = t[(i + 1) % 3];
      outline.push_back(a);
      const auto found = inserted.find({b, a});
      if (found == inserted.end()) continue;
      split[i] = true;
      outline.insert(outline.end(), found->second.rbegin(), found->second.rend());
    }
    const int splits = split[0] + split[1] + split[2];
    if (splits == 0) {
      comp_faces.push_back(t);
      comp_face_source.push_back(source);
      continue;
    }
    int32_t hub;
    size_t from = 0;  // the outline position the fan starts at
    if (splits == 1) {
      const int i = split[0] ? 0 : split[1] ? 1 : 2;
      hub = t[(i + 2) % 3];  // the corner opposite the split edge
      from = static_cast<size_t>(std::find(outline.begin(), outline.end(), hub) - outline.begin());
    } else {
      Vec3 centroid{0, 0, 0};
      for (int32_t v : t)
        centroid = add(centroid, scale(comp.positions[v], 1.0 / 3));
      comp.positions.push_back(centroid);
      hub = static_cast<int32_t>(comp.positions.size() - 1);
    }
    const size_t m = outline.size();
    for (size_t j = 0; j < m; ++j) {
      const int32_t p = outline[(from + j) % m], q = outline[(from + j + 1) % m];
      if (p == hub || q == hub) continue;
      comp_faces.push_back({p, q, hub});
      comp_face_source.push_back(source);
    }
  }

  // Step 6: deformation, rim pinned to the embedded rim.
  step("deform");
  // The rim's frames follow the wall at the component's scale (smoothed normals).
  std::vector<Vec3> rim_normals;
  for (int32_t v : emb.rim)
    rim_normals.push_back(smooth->along(emb.positions[v]));
  // Rim noise: how far the embedded rim strays from the smooth (quadratic) surface that
  // fits it best. Curvature fits; photogrammetric noise and bumps do not.
  std::vector<Vec3> rim_points;
  for (int32_t v : emb.rim)
    rim_points.push_back(emb.positions[v]);
  r.rim_noise = detail::quadric_residual(rim_points, pose.centre, pose.right, pose.up, pose.normal);
  const FuseOptions::Frames frames = forced_frames.value_or(options.frames);
  const bool component_frames =
      frames == FuseOptions::Frames::Component ||
      (frames == FuseOptions::Frames::Auto && r.rim_noise > options.rim_noise_share * fp.min_size);
  r.frames = component_frames ? "component" : "surface";
  DeformInput in;
  in.rest = comp.positions;
  in.triangles = comp_faces;
  in.rim = rim_ids;
  for (int32_t v : emb.rim)
    in.rim_target.push_back(emb.positions[v]);
  if (!component_frames) {
    for (const Vec3& n : rim_normals)
      in.rim_rotation.push_back(minimal_rotation(pose.normal, n));
  }
  Result<DeformResult> deformed = deform_component(in);
  if (!deformed) {
    r.status = ComponentResult::Status::Failed;
    r.reason =
        "deformation failed: " +
        (deformed.diagnostics.empty() ? std::string("?") : deformed.diagnostics.items()[0].message);
    return r;
  }

  // The component's texture: the photo under it, or the library's (see photo_texture.hpp).
  std::vector<FaceLook> looks(comp_faces.size());
  const bool want_photo =
      pl.texture.empty() ? options.texture == FuseOptions::Texture::Photo : pl.texture == "photo";
  bool photo = false;
  if (want_photo) {
    // Each vertex at its projection on the seed's tangent plane, as ∂Q was drawn in u;
    // the rim's vertices where the embedding put them, so they match the strip exactly.
    std::vector<Vec2> vertex_u(comp.positions.size());
    for (size_t i = 0; i < comp.positions.size(); ++i) {
      const Vec3 d = sub(comp.positions[i], plane_origin);
      vertex_u[i] = {dot(d, plane_x), dot(d, plane_y)};
    }
    for (size_t i = 0; i < emb.rim.size(); ++i)
      vertex_u[rim_ids[i]] = emb.plane[emb.rim[i]];
    std::vector<int32_t> textured_material(patch.faces.size(), kNone);
    for (size_t f = 0; f < patch.faces.size(); ++f) {
      const int32_t m = mesh.material()[patch.faces[f]];
      if (m != kNone &&
          (!mesh.materials()[m].texture.empty() || !mesh.materials()[m].texture_path.empty()))
        textured_material[f] = m;
    }
    const detail::PhotoTexture pt = detail::photo_texture(
        {&patch.geometry.triangles, &u, &patch.face_uv, &textured_material}, vertex_u, comp_faces);
    if (pt.problem.empty()) {
      photo = true;
      for (size_t j = 0; j < comp_faces.size(); ++j)
        looks[j] = {pt.material[j], pt.uv[j]};
    } else {
      r.texture_reason = pt.problem;
    }
  }
  if (!photo) {
    for (size_t j = 0; j < comp_faces.size(); ++j)
      looks[j] = library_look(entry, comp_face_source[j], comp_faces[j], rim_place);
  }
  r.texture = photo ? "photo" : "library";

  // Step 8: stitch, S_i = (S_{i-1} \ U_i) ∪ V_i, undone if the mesh refuses a face.
  step("stitch");
  std::vector<Removed>& removed = edit.removed;
  std::map<uint32_t, Point3> touched_vertices;  // Euler::remove_face drops isolated ones
  // What goes: the strip's faces first (the strip's triangles name them by position in
  // this list), then the faces inside the rim and those under the component.
  std::vector<FaceIndex> going;
  for (int32_t f : emb.replaced_faces)
    going.push_back(patch.faces[f]);
  for (int32_t f : emb.inside_faces)
    going.push_back(patch.faces[f]);
  for (FaceIndex f : site.under) {
    if (std::find(going.begin(), going.end(), f) == going.end()) going.push_back(f);
  }
  // The border as it was around the edit, so a new border edge anywhere shows (the
  // faces under the component must be enclosed by the rim, or their removal opens one).
  std::set<std::pair<Point3, Point3>> border_before;
  for (FaceIndex face : going) {
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(face), sm)) {
      for (HalfedgeIndex g : CGAL::halfedges_around_target(h, sm)) {
        for (HalfedgeIndex b : {g, sm.opposite(g)}) {
          if (sm.is_border(b))
            border_before.insert({sm.point(sm.source(b)), sm.point(sm.target(b))});
        }
      }
    }
  }
  for (FaceIndex face : going) {
    Removed rec{};
    int k = 0;
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(face), sm)) {
      rec.v[k] = sm.target(h);
      rec.p[k] = sm.point(sm.target(h));
      rec.uv[k++] = mesh.uv()[h];
      touched_vertices.emplace(sm.target(h).idx(), sm.point(sm.target(h)));
    }
    rec.material = mesh.material()[face];
    rec.group = mesh.group()[face];
    removed.push_back(rec);
    CGAL::Euler::remove_face(sm.halfedge(face), sm);
  }
  std::vector<VertexIndex> removed_vertices;  // isolated by the removal; kept for undo
  std::vector<Point3> removed_points;
  for (const auto& [vi, p] : touched_vertices) {
    if (sm.is_removed(VertexIndex(vi))) {
      removed_vertices.push_back(VertexIndex(vi));
      removed_points.push_back(p);
    }
  }
  std::vector<VertexIndex>& new_vertices = edit.new_vertices;
  std::vector<VertexIndex> strip_vertex(emb.positions.size(), SurfaceMesh::null_vertex());
  for (size_t i = 0; i < emb.positions.size(); ++i) {
    if (emb.original[i] != kNone) {
      const VertexIndex v = patch.vertices[emb.original[i]];
      if (!sm.is_removed(v)) strip_vertex[i] = v;
    }
  }
  auto strip_handle = [&](int32_t i) {
    if (strip_vertex[i] == SurfaceMesh::null_vertex()) {
      strip_vertex[i] = sm.add_vertex(to_point(emb.positions[i]));
      new_vertices.push_back(strip_vertex[i]);
    }
    return strip_vertex[i];
  };
  std::vector<FaceIndex>& new_faces = edit.new_faces;
  bool ok = true;
  auto add = [&](VertexIndex a, VertexIndex b, VertexIndex c) {
    const FaceIndex f = sm.add_face(a, b, c);
    if (f == SurfaceMesh::null_face())
      ok = false;
    else
      new_faces.push_back(f);
    return f;
  };
  for (size_t s = 0; s < emb.strip.size() && ok; ++s) {
    const Tri& t = emb.strip[s];
    const FaceIndex f = add(strip_handle(t[0]), strip_handle(t[1]), strip_handle(t[2]));
    if (f == SurfaceMesh::null_face()) break;
    const Removed& rec =
        removed[std::find(emb.replaced_faces.begin(), emb.replaced_faces.end(), emb.strip_face[s]) -
                emb.replaced_faces.begin()];
    mesh.material()[f] = rec.material;
    mesh.group()[f] = rec.group;
    set_corner_uv(mesh, f, {strip_vertex[t[0]], strip_vertex[t[1]], strip_vertex[t[2]]},
                  emb.strip_uv[s]);
  }
  const int32_t group = group_for(spec.semantic, instance);
  std::vector<VertexIndex> comp_vertex(comp.positions.size(), SurfaceMesh::null_vertex());
  for (size_t i = 0; i < emb.rim.size(); ++i)
    comp_vertex[rim_ids[i]] = strip_handle(emb.rim[i]);
  for (size_t i = 0; i < comp.positions.size() && ok; ++i) {
    if (comp_vertex[i] != SurfaceMesh::null_vertex()) continue;
    comp_vertex[i] = sm.add_vertex(to_point(deformed->positions[i]));
    new_vertices.push_back(comp_vertex[i]);
  }
  for (size_t j = 0; j < comp_faces.size() && ok; ++j) {
    const Tri& t = comp_faces[j];
    const std::array<VertexIndex, 3> v{comp_vertex[t[0]], comp_vertex[t[1]], comp_vertex[t[2]]};
    const FaceIndex f = add(v[0], v[1], v[2]);
    if (f == SurfaceMesh::null_face()) break;
    mesh.group()[f] = group;
    mesh.material()[f] = looks[j].material;
    set_corner_uv(mesh, f, v, looks[j].uv);
  }
  step("validate");
  // Validation: no new border edge anywhere around the edit (the rim must be closed on
  // both sides, and what was under the component enclosed by the rim). Compared by
  // position: a border vertex whose faces were all replaced was dropped by the removal
  // and added again, under a new index.
  if (ok) {
    std::vector<VertexIndex> around;
    for (const auto& [vi, p] : touched_vertices) {
      if (!sm.is_removed(VertexIndex(vi))) around.push_back(VertexIndex(vi));
    }
    around.insert(around.end(), new_vertices.begin(), new_vertices.end());
    for (size_t i = 0; i < around.size() && ok; ++i) {
      const VertexIndex v = around[i];
      if (sm.is_removed(v) || sm.halfedge(v) == SurfaceMesh::null_halfedge()) continue;
      for (HalfedgeIndex g : CGAL::halfedges_around_target(sm.halfedge(v), sm)) {
        for (HalfedgeIndex b : {g, sm.opposite(g)}) {
          if (sm.is_border(b) &&
              !border_before.count({sm.point(sm.source(b)), sm.point(sm.target(b))})) {
            ok = false;
          }
        }
      }
    }
    if (!ok) r.reason = "validation: the fused patch would open a new border edge";
  }
  if (ok) {
    // No new self-intersection: the new faces against each other and their neighbours.
    std::set<uint32_t> range_set;
    for (FaceIndex f : new_faces) {
      range_set.insert(f.idx());
      for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
        for (FaceIndex n : CGAL::faces_around_target(sm.halfedge(v), sm)) {
          if (n != SurfaceMesh::null_face()) range_set.insert(n.idx());
        }
      }
    }
    std::vector<FaceIndex> range;
    for (uint32_t f : range_set)
      range.push_back(FaceIndex(f));
    std::vector<std::pair<FaceIndex, FaceIndex>> pairs;
    CGAL::Polygon_mesh_processing::self_intersections(range, sm, std::back_inserter(pairs));
    const std::set<FaceIndex> fresh(new_faces.begin(), new_faces.end());
    for (const auto& [fa, fb] : pairs) {
      if (fresh.count(fa) || fresh.count(fb)) {
        ok = false;
        r.reason = "validation: the fused patch intersects itself or the surface around it";
        break;
      }
    }
  } else if (r.reason.empty()) {
    r.reason = "validation: the mesh refused a face (non-manifold result)";
  }
  if (ok) {
    // Nothing collides: the new faces against the whole building, not only the faces
    // around them (a balcony's slab reaching the wall across a courtyard, two components
    // at a building's corner, a door sill through the terrain).
    if (std::string hit = collision(new_faces); !hit.empty()) {
      ok = false;
      r.reason = "validation: the component cuts " + hit;
    }
  }
  if (!ok) {
    if (const size_t lost = roll_back(edit); lost > 0) r.reason += lost_faces_note(lost);
    r.status = ComponentResult::Status::Failed;
    r.texture.clear();
    r.texture_reason.clear();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  for (FaceIndex f : new_faces)
    remember_added(f);
  r.faces_removed = removed.size();
  r.faces_added = new_faces.size();
  r.quality = patch_quality(new_faces);
  edit.clear();  // committed
  r.status = ComponentResult::Status::Fused;
  r.group = group_name(spec.semantic, instance);
  // k(Q): the deformed component against its posed library shape (the rim's split points
  // at their places on the posed rim).
  for (size_t i = 0; i < comp.positions.size(); ++i) {
    const Vec3 at = comp_vertex[i] == SurfaceMesh::null_vertex() ? deformed->positions[i]
                                                                 : to_vec(sm.point(comp_vertex[i]));
    r.shape_deviation = std::max(r.shape_deviation, norm(sub(at, comp.positions[i])));
  }
  r.intact = r.shape_deviation <= options.intact_share * fp.min_size;
  r.component_faces = comp_faces.size();
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace semanticmesh::fusion
