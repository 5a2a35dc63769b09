// The two ablations `semanticmesh compare` runs next to the method (FuseOptions): the
// whole patch re-triangulated without its original edges (the commercial tool's way), and
// a planar projection instead of the geodesic-vector parameterization (figure 7h).

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/fuser.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/synth/components.hpp"

namespace semanticmesh::fusion {
namespace {

constexpr double kPi = 3.141592653589793;

// A 6 x 6 m wall in z = 0 facing +z on a sheared lattice (0.2 m rows, each shifted
// 0.1 m), every cell cut along its long diagonal (0.36 m; the short one is 0.22 m): none of those
// diagonals is Delaunay, so a Delaunay re-triangulation replaces every one it reaches. uv =
// position / 6.
MeshSoup sheared_wall() {
  MeshSoup m;
  constexpr int n = 30;
  constexpr double step = 0.2, shift = 0.1;
  auto id = [](int i, int j) { return static_cast<int32_t>(j * (n + 1) + i); };
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      m.positions.push_back({i * step + (j % 2) * shift, j * step, 0});
      m.texcoords.push_back({m.positions.back()[0] / 6, m.positions.back()[1] / 6});
    }
  }
  Material facade;
  facade.name = "facade";
  m.materials.push_back(facade);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Cells of even rows lean right: their long diagonal is (i, j)-(i+1, j+1); odd
      // rows lean left: (i+1, j)-(i, j+1).
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (j % 2 == 0) {
        m.add_triangle({a, b, c}, 0, kNone, {a, b, c});
        m.add_triangle({a, c, d}, 0, kNone, {a, c, d});
      } else {
        m.add_triangle({a, b, d}, 0, kNone, {a, b, d});
        m.add_triangle({b, c, d}, 0, kNone, {b, c, d});
      }
    }
  }
  return m;
}

using Edge = std::pair<Vec3, Vec3>;
Edge edge(const Vec3& a, const Vec3& b) {
  return a < b ? Edge{a, b} : Edge{b, a};
}
std::set<Edge> edges_of(const MeshSoup& s) {
  std::set<Edge> out;
  for (const Tri& t : s.triangles) {
    for (int k = 0; k < 3; ++k)
      out.insert(edge(s.positions[t[k]], s.positions[t[(k + 1) % 3]]));
  }
  return out;
}

Placement window_at(const Vec3& centre, const Vec3& normal, const std::string& id = "w") {
  Placement p;
  p.id = id;
  p.component = "window";
  p.centre = centre;
  p.normal = normal;
  p.up = {0, 0, 1};
  p.width = 1.2;
  p.height = 1.4;
  return p;
}

struct Kept {
  size_t original = 0, kept = 0;
};

// Original edges of the patch around (3, 3) that the rim does not reach - both ends
// within the patch radius (1.38 m) and outside the rim's box by 0.1 m - and how many of
// them the result still has as they were.
Kept interior_edges_kept(const MeshSoup& before, const MeshSoup& after, bool diagonals_only) {
  const std::set<Edge> now = edges_of(after);
  Kept k;
  for (const Edge& e : edges_of(before)) {
    bool in = true;
    for (const Vec3& p : {e.first, e.second}) {
      const double dx = p[0] - 3, dy = p[1] - 3;
      in = in && std::hypot(dx, dy) < 1.3 && (std::abs(dx) > 0.7 || std::abs(dy) > 0.8);
    }
    if (!in || (diagonals_only && e.first[1] == e.second[1])) continue;
    if (diagonals_only && std::hypot(e.first[0] - e.second[0], e.first[1] - e.second[1]) < 0.3)
      continue;  // the rows and the short sides: Delaunay edges either way
    ++k.original;
    k.kept += now.count(e);
  }
  return k;
}

TEST(FuseVariants, RetriangulateLosesTheOriginalEdgesOfThePatchAndKeepsTheTexture) {
  const MeshSoup soup = sheared_wall();
  Placement wall_up = window_at({3, 3, 0}, {0, 0, 1});
  wall_up.up = {0, 1, 0};
  std::map<FuseOptions::Embedding, MeshSoup> out;
  for (FuseOptions::Embedding e :
       {FuseOptions::Embedding::KeepOriginalEdges, FuseOptions::Embedding::Retriangulate}) {
    Result<Mesh> mesh = build_mesh(soup);
    ASSERT_TRUE(mesh.ok());
    FuseOptions o;
    o.embedding = e;
    Fuser fuser(*mesh, synth::default_component_library(), o);
    const ComponentResult r = fuser.fuse(wall_up, 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused)
        << (e == FuseOptions::Embedding::Retriangulate) << " " << r.reason;
    out[e] = to_soup(*mesh);
    const TopologyReport t = analyze_topology(out[e]);
    EXPECT_EQ(t.border_loops, 1u);
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u);
  }
  const MeshSoup& kept = out[FuseOptions::Embedding::KeepOriginalEdges];
  const MeshSoup& retri = out[FuseOptions::Embedding::Retriangulate];
  // The method keeps the long diagonals near the window (measured: all 33; the strip's
  // refinement could split one); the re-triangulation flips every one of them and keeps
  // exactly the rest, the rows and short sides, which are Delaunay edges already.
  const Kept d_kept = interior_edges_kept(soup, kept, true);
  const Kept d_retri = interior_edges_kept(soup, retri, true);
  const Kept all_kept = interior_edges_kept(soup, kept, false);
  const Kept all_retri = interior_edges_kept(soup, retri, false);
  std::printf("long diagonals kept: %zu of %zu (method), %zu of %zu (re-triangulated)\n",
              d_kept.kept, d_kept.original, d_retri.kept, d_retri.original);
  std::printf("edges kept: %zu of %zu (method), %zu of %zu (re-triangulated)\n", all_kept.kept,
              all_kept.original, all_retri.kept, all_retri.original);
  ASSERT_GT(d_kept.original, 30u);
  EXPECT_GE(d_kept.kept * 10, d_kept.original * 9);
  EXPECT_GE(all_kept.kept * 10, all_kept.original * 9);
  EXPECT_EQ(d_retri.kept, 0u);
  EXPECT_EQ(all_retri.kept, all_retri.original - d_retri.original);
  // Faces far from the window are the original ones in both.
  const std::set<Edge> far_before = [&] {
    std::set<Edge> s;
    for (const Edge& e : edges_of(soup)) {
      if (std::hypot(e.first[0] - 3, e.first[1] - 3) > 2.5) s.insert(e);
    }
    return s;
  }();
  for (const MeshSoup* m : {&kept, &retri}) {
    const std::set<Edge> now = edges_of(*m);
    for (const Edge& e : far_before)
      EXPECT_TRUE(now.count(e));
  }
  // The texture: every face of the wall keeps the material and uv = position / 6 at every
  // corner (an affine map, so a corner taken from the face next to it is exact too).
  for (const MeshSoup* m : {&kept, &retri}) {
    size_t wall_faces = 0;
    for (size_t f = 0; f < m->face_count(); ++f) {
      const int32_t g = m->face_group[f];
      if (g != kNone && m->groups[g].instance >= 0) continue;  // the window
      ++wall_faces;
      EXPECT_EQ(m->face_material[f], 0);
      for (int k = 0; k < 3; ++k) {
        const int32_t t = m->triangle_texcoords[f][k];
        ASSERT_NE(t, kNone);
        const Vec3& q = m->positions[m->triangles[f][k]];
        EXPECT_NEAR(m->texcoords[t][0], q[0] / 6, 1e-12);
        EXPECT_NEAR(m->texcoords[t][1], q[1] / 6, 1e-12);
        EXPECT_EQ(q[2], 0.0);
      }
    }
    EXPECT_GT(wall_faces, 700u);
  }
}

// A vertical cylinder wall of radius 1.5 m facing outwards (7-degree columns from -63 to
// 63 degrees, 0.2 m rows, 0 <= z <= 4), and the window wrapped onto it by arc length as the
// synthetic district's reference wraps components onto its curved walls.
constexpr double kRadius = 1.5;
Vec3 on_cylinder(double s, double z, double out = 0) {
  const double a = s / kRadius;
  return {(kRadius + out) * std::sin(a), -(kRadius + out) * std::cos(a), z};
}
MeshSoup cylinder_wall() {
  MeshSoup m;
  // No column lies within the collapse step's reach (a fifth of a rim edge, 4 cm in u)
  // of either rim: at 23 and 24 degrees they fall between the 21 and 28 degree columns.
  constexpr int columns = 18, rows = 20;
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= columns; ++i)
      m.positions.push_back(on_cylinder(kRadius * (i - columns / 2) * 7 * kPi / 180, j * 0.2));
  }
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < columns; ++i) {
      const auto a = static_cast<int32_t>(j * (columns + 1) + i), b = a + 1, c = a + columns + 2,
                 d = a + columns + 1;
      m.add_triangle({a, b, c});
      m.add_triangle({a, c, d});
    }
  }
  return m;
}

TEST(FuseVariants, PlanarProjectionMisplacesTheRimOnACurvedWall) {
  const std::vector<Component> library = synth::default_component_library();
  const Component* window = nullptr;
  for (const Component& c : library) {
    if (c.spec.name == "window") window = &c;
  }
  ASSERT_NE(window, nullptr);
  MeshSoup reference = window->mesh;
  for (Vec3& q : reference.positions)
    q = on_cylinder(q[0], 2 + q[1], q[2]);

  const Placement p = window_at(on_cylinder(0, 2), {0, -1, 0});
  std::map<FuseOptions::Parameterization, double> width, beta;
  for (FuseOptions::Parameterization k : {FuseOptions::Parameterization::GeodesicVectors,
                                          FuseOptions::Parameterization::PlanarProjection}) {
    Result<Mesh> mesh = build_mesh(cylinder_wall());
    ASSERT_TRUE(mesh.ok());
    FuseOptions o;
    o.parameterization = k;
    o.frames = FuseOptions::Frames::Surface;
    Fuser fuser(*mesh, library, o);
    const ComponentResult r = fuser.fuse(p, 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    const MeshSoup group = extract_group(to_soup(*mesh), r.group);
    // The rim's width along the wall: its angular span times the radius.
    double lo = 1e9, hi = -1e9;
    for (const auto& loop : border_loops(group)) {
      for (int32_t v : loop) {
        const double a = std::atan2(group.positions[v][0], -group.positions[v][1]);
        lo = std::min(lo, a);
        hi = std::max(hi, a);
      }
    }
    width[k] = (hi - lo) * kRadius;
    beta[k] = hausdorff_distance(group, reference, {0.01});
  }
  const double geodesic = width[FuseOptions::Parameterization::GeodesicVectors];
  const double planar = width[FuseOptions::Parameterization::PlanarProjection];
  std::printf("rim width along the wall: geodesic %.4f m, planar %.4f m (placement 1.2 m)\n",
              geodesic, planar);
  std::printf("beta against the wrapped window: geodesic %.4f m, planar %.4f m\n",
              beta[FuseOptions::Parameterization::GeodesicVectors],
              beta[FuseOptions::Parameterization::PlanarProjection]);
  // Geodesic vectors keep lengths along the surface; the projection stretches the rim to
  // 2 R asin(0.6 / R) = 1.2347 m.
  EXPECT_NEAR(geodesic, 1.2, 0.01);
  EXPECT_NEAR(planar, 2 * kRadius * std::asin(0.6 / kRadius), 0.01);
  EXPECT_GT(beta[FuseOptions::Parameterization::PlanarProjection],
            beta[FuseOptions::Parameterization::GeodesicVectors] + 0.005);
}

}  // namespace
}  // namespace semanticmesh::fusion
