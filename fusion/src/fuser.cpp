#include "semanticmesh/fusion/fuser.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <unordered_map>

#include "embed.hpp"
#include "patch.hpp"
#include "photo_texture.hpp"
#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/deform.hpp"
#include "semanticmesh/fusion/pose.hpp"
#include "semanticmesh/fusion/quality.hpp"

namespace semanticmesh::fusion {
namespace {

// Triangles are copied into the tree: faces removed by later fusions must not be read
// through the mesh (a face-graph primitive would follow their dead halfedges).
using TriangleList = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleList::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr double kPi = 3.141592653589793;

Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 normalized(const Vec3& a) {
  const double n = norm(a);
  return {a[0] / n, a[1] / n, a[2] / n};
}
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
      return Mesh::no_uv();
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

  static uint64_t cell_key(int64_t x, int64_t y, int64_t z) {
    const auto pack = [](int64_t v) {
      return static_cast<uint64_t>(v + (int64_t{1} << 20)) & 0x1FFFFFull;
    };
    return pack(x) | pack(y) << 21 | pack(z) << 42;
  }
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
    std::set<uint32_t> seen;
    for (int64_t x = cell_of(c[0] - best_d); x <= cell_of(c[0] + best_d); ++x) {
      for (int64_t y = cell_of(c[1] - best_d); y <= cell_of(c[1] + best_d); ++y) {
        for (int64_t z = cell_of(c[2] - best_d); z <= cell_of(c[2] + best_d); ++z) {
          auto it = added_cells.find(cell_key(x, y, z));
          if (it == added_cells.end()) continue;
          for (FaceIndex f : it->second) {
            if (sm.is_removed(f) || !seen.insert(f.idx()).second) continue;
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
          }
        }
      }
    }
    return {best_face, best};
  }

  // True when the new strip would reuse, in the same direction, an edge that a face the
  // rim does not touch already has: the flattened patch then lies over itself there.
  bool overlaps_untouched(const detail::Patch& patch, const detail::Embedding& emb) const {
    const SurfaceMesh& sm = mesh.surface();
    std::set<uint32_t> replaced;
    for (int32_t f : emb.replaced_faces)
      replaced.insert(patch.faces[f].idx());
    for (const Tri& t : emb.strip) {
      for (int k = 0; k < 3; ++k) {
        const int32_t a = emb.original[t[k]], b = emb.original[t[(k + 1) % 3]];
        if (a == kNone || b == kNone) continue;
        const HalfedgeIndex h = sm.halfedge(patch.vertices[a], patch.vertices[b]);
        if (h != SurfaceMesh::null_halfedge() && !sm.is_border(h) &&
            !replaced.count(sm.face(h).idx()))
          return true;
      }
    }
    return false;
  }

  ComponentResult fuse(const Placement& pl, int instance);
};

Fuser::Fuser(Mesh& mesh, std::vector<Component> library, FuseOptions options)
    : impl_(std::make_unique<Impl>(mesh, std::move(library), options)) {}
Fuser::~Fuser() = default;

ComponentResult Fuser::fuse(const Placement& placement, int instance) {
  ComponentResult r = impl_->fuse(placement, instance);
  // With Auto frames, a patch that intersects the surface around it is tried once more
  // with the other frames: on a bulging façade the rigid component frame often clears
  // the bulge where the surface frames bend the component into it (and vice versa).
  if (impl_->options.frames == FuseOptions::Frames::Auto &&
      r.status == ComponentResult::Status::Failed &&
      r.reason.find("intersects") != std::string::npos) {
    impl_->forced_frames =
        r.frames == "surface" ? FuseOptions::Frames::Component : FuseOptions::Frames::Surface;
    ComponentResult second = impl_->fuse(placement, instance);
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

  // Step 2: seed and radius.
  const auto [seed_face, seed_point] = closest(pose.centre, options.max_seed_distance);
  if (seed_face == SurfaceMesh::null_face()) {
    return reject("off the facade: no surface within " + format_double(options.max_seed_distance) +
                  " m of the placement's centre");
  }
  SurfaceMesh& sm = mesh.surface();
  if (const int32_t g = mesh.group()[seed_face];
      g != kNone && is_component_class(mesh.groups()[g].semantic)) {
    return reject("overlaps " + mesh.groups()[g].name + ", fused before");
  }
  const Vec3 seed_normal = detail::face_normal(sm, seed_face);
  if (dot(seed_normal, pose.normal) <= 0) return reject("the normal points into the building");
  const double half_diagonal = 0.5 * std::hypot(pl.width, pl.height);
  double radius = options.radius_factor * half_diagonal;
  r.patch_radius = radius;

  // Steps 3-5: patch, parameterization, embedding; the patch grows until it holds the rim.
  std::vector<Vec3> rim3d;
  for (int32_t v : entry.rim)
    rim3d.push_back(pose.apply(entry.component.mesh.positions[v]));
  detail::Patch patch;
  detail::Embedding emb;
  std::vector<Vec2> u;
  Vec3 plane_origin{0, 0, 0}, plane_x{1, 0, 0}, plane_y{0, 1, 0};  // the seed frame of u
  std::string last_problem;
  // Radii to try: the planned one, smaller ones (a patch reaching a saddle vertex, such as
  // an inner corner under the roof, cannot be flattened without overlap), then larger.
  const double base_radius = radius;
  for (double factor : {1.0, 0.8, 0.68, 1.35, 1.8, 2.4}) {
    radius = base_radius * factor;
    patch = detail::select_patch(mesh, seed_face, seed_point, radius);
    if (!patch.is_disk) {
      last_problem =
          "the patch is not a disk (" + std::to_string(patch.boundary_loops) + " boundary loops)";
      continue;
    }
    patch.geometry.x_axis = pose.right;
    // ∂Q in the seed frame: projected on the seed vertex's tangent plane.
    const Vec3 p1 = patch.geometry.positions[patch.geometry.seed];
    const Vec3 n1 = normalized(vertex_normals(patch.geometry)[patch.geometry.seed]);
    const Vec3 x =
        normalized(sub(pose.right, {n1[0] * dot(pose.right, n1), n1[1] * dot(pose.right, n1),
                                    n1[2] * dot(pose.right, n1)}));
    const Vec3 y = cross(n1, x);
    plane_origin = p1;
    plane_x = x;
    plane_y = y;
    if (options.parameterization == FuseOptions::Parameterization::PlanarProjection) {
      // The ablation: the patch projected on the same plane the rim is projected on.
      u.clear();
      for (const Vec3& q : patch.geometry.positions)
        u.push_back({dot(sub(q, p1), x), dot(sub(q, p1), y)});
    } else {
      u = parameterize_geodesic_vectors(patch.geometry);
    }
    std::vector<Vec2> rim2d;
    for (const Vec3& q : rim3d)
      rim2d.push_back({dot(sub(q, p1), x), dot(sub(q, p1), y)});
    // Step 7 may re-triangulate a face next to the rim unless it holds a component or
    // turns away from the façade (a roof across the eaves, the next wall round a corner).
    std::vector<bool> remeshable(patch.faces.size()), holds_component(patch.faces.size());
    for (size_t f = 0; f < patch.faces.size(); ++f) {
      const int32_t g = mesh.group()[patch.faces[f]];
      holds_component[f] = g != kNone && is_component_class(mesh.groups()[g].semantic);
      remeshable[f] = !holds_component[f] && angle_deg(detail::face_normal(sm, patch.faces[f]),
                                                       pose.normal) <= options.max_normal_angle_deg;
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
    if (emb.problem.empty()) break;
    last_problem = emb.problem;
  }
  if (!patch.is_disk || !emb.problem.empty()) return reject(last_problem);

  // The surface under the rim must face the placement, and must not hold a component yet.
  // (The other faces the strip replaces were chosen to pass both tests.)
  for (int32_t f : emb.touched_faces) {
    const FaceIndex face = patch.faces[f];
    const int32_t g = mesh.group()[face];
    if (g != kNone && is_component_class(mesh.groups()[g].semantic)) {
      return reject("overlaps " + mesh.groups()[g].name + ", fused before");
    }
    if (angle_deg(detail::face_normal(sm, face), pose.normal) > options.max_normal_angle_deg) {
      return reject("the rim crosses a sharp edge (a roof edge or a building corner)");
    }
  }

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
  // Fan-split the one component face on each rim edge that received new vertices.
  std::vector<Tri> comp_faces;
  std::vector<int32_t> comp_face_source;  // the library face each one comes from
  for (const Tri& t : comp.triangles) {
    const auto source = static_cast<int32_t>(&t - comp.triangles.data());
    bool split = false;
    for (int i = 0; i < 3 && !split; ++i) {
      const int32_t a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
      // The face runs b -> a where the rim runs a -> b (the rim runs against its faces).
      auto found = inserted.find({b, a});
      if (found == inserted.end()) continue;
      std::vector<int32_t> chain{a};
      for (auto rit = found->second.rbegin(); rit != found->second.rend(); ++rit)
        chain.push_back(*rit);
      chain.push_back(b);
      for (size_t j = 0; j + 1 < chain.size(); ++j) {
        comp_faces.push_back({chain[j], chain[j + 1], c});
        comp_face_source.push_back(source);
      }
      split = true;
    }
    if (!split) {
      comp_faces.push_back(t);
      comp_face_source.push_back(source);
    }
  }

  // Step 6: deformation, rim pinned to the embedded rim.
  std::vector<Vec3> rim_normals;
  for (int32_t f : emb.rim_face) {
    rim_normals.push_back(f == kNone ? pose.normal : detail::face_normal(sm, patch.faces[f]));
  }
  // Rim noise: how far the embedded rim strays from the smooth (quadratic) surface that
  // fits it best. Curvature fits; photogrammetric noise and bumps do not.
  std::vector<Vec3> rim_points;
  for (int32_t v : emb.rim)
    rim_points.push_back(emb.positions[v]);
  r.rim_noise = detail::quadric_residual(rim_points, pose.centre, pose.right, pose.up, pose.normal);
  const FuseOptions::Frames frames = forced_frames.value_or(options.frames);
  const bool component_frames =
      frames == FuseOptions::Frames::Component ||
      (frames == FuseOptions::Frames::Auto && r.rim_noise > options.rim_noise_threshold);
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
  struct Removed {
    std::array<VertexIndex, 3> v;
    std::array<Point3, 3> p;
    std::array<Vec2, 3> uv;
    int32_t material, group;
  };
  std::vector<Removed> removed;
  std::map<uint32_t, Point3> touched_vertices;  // Euler::remove_face drops isolated ones
  for (int32_t f : emb.replaced_faces) {
    const FaceIndex face = patch.faces[f];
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
  std::vector<VertexIndex> new_vertices;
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
  std::vector<FaceIndex> new_faces;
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
  // Validation: no new border edges inside the edit (the rim must be closed on both sides).
  if (ok) {
    for (FaceIndex f : new_faces) {
      for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
        if (!sm.is_border(sm.opposite(h))) continue;
        // A border edge is allowed only where the old patch had one (the mesh's own border).
        // Compared by position: a border vertex whose faces were all replaced was
        // dropped by the removal and added again, under a new index.
        bool was_border = false;
        const VertexIndex a = sm.source(h), b = sm.target(h);
        for (const Removed& rec : removed) {
          for (int k = 0; k < 3; ++k) {
            if (rec.p[k] == sm.point(a) && rec.p[(k + 1) % 3] == sm.point(b)) was_border = true;
          }
        }
        if (!was_border) {
          ok = false;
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
  if (!ok) {
    // Roll back: this component leaves the mesh as it was (with new element indices).
    for (FaceIndex f : new_faces)
      CGAL::Euler::remove_face(sm.halfedge(f), sm);
    for (VertexIndex v : new_vertices) {
      if (!sm.is_removed(v)) sm.remove_vertex(v);
    }
    std::map<uint32_t, VertexIndex> back;
    for (size_t i = 0; i < removed_vertices.size(); ++i)
      back[removed_vertices[i].idx()] = sm.add_vertex(removed_points[i]);
    for (const Removed& rec : removed) {
      std::array<VertexIndex, 3> v = rec.v;
      for (VertexIndex& x : v) {
        if (auto b = back.find(x.idx()); b != back.end()) x = b->second;
      }
      const FaceIndex f = sm.add_face(v[0], v[1], v[2]);
      if (f == SurfaceMesh::null_face()) continue;
      remember_added(f);
      mesh.material()[f] = rec.material;
      mesh.group()[f] = rec.group;
      set_corner_uv(mesh, f, v, rec.uv);
    }
    r.status = ComponentResult::Status::Failed;
    r.texture.clear();
    r.texture_reason.clear();
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return r;
  }
  for (FaceIndex f : new_faces)
    remember_added(f);
  r.status = ComponentResult::Status::Fused;
  r.group = group_name(spec.semantic, instance);
  r.faces_removed = removed.size();
  r.faces_added = new_faces.size();
  r.component_faces = comp_faces.size();
  // α of eq. 8 for this component: k(Q) = 1 (fused intact), q = mean shape quality of the
  // new patch V_i (strip and component).
  double q = 0;
  for (FaceIndex f : new_faces) {
    const HalfedgeIndex h = sm.halfedge(f);
    q += triangle_quality(to_vec(sm.point(sm.source(h))), to_vec(sm.point(sm.target(h))),
                          to_vec(sm.point(sm.target(sm.next(h)))));
  }
  r.quality = new_faces.empty() ? 0 : q / static_cast<double>(new_faces.size());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace semanticmesh::fusion
