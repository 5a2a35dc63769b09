// The fusion of one component into a planar textured wall: what the method promises
// about the original surface (kept exactly outside the rim) and about the component.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <new>
#include <random>
#include <set>
#include <stdexcept>
#include <string>

#include "failure_printer.hpp"
#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/mesh/geometry_checks.hpp"
#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/synth/facade_block.hpp"
#include "test_support.hpp"

namespace semanticmesh::fusion {
namespace {

using testing::window_at;

// A 12 m x 10 m wall in the plane z = 0 facing +z, 1 m grid, uv = position / size.
Mesh wall() {
  Result<Mesh> m = build_mesh(testing::grid_soup(12, 10, true, false));
  EXPECT_TRUE(m.ok());
  return std::move(*m);
}

// Distance from p to the nearest of `positions`.
double nearest(const std::vector<Vec3>& positions, const Vec3& p) {
  double best = 1e300;
  for (const Vec3& q : positions)
    best = std::min(best, distance(p, q));
  return best;
}

TEST(Fuser, KeepsTheOriginalSurfaceExactlyOutsideTheRim) {
  Mesh mesh = wall();
  const MeshSoup before = to_soup(mesh);
  Fuser fuser(mesh, synth::default_component_library());
  const ComponentResult r = fuser.fuse(window_at(6.3, 5.2), 7);
  ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
  EXPECT_EQ(r.group, "window_0007");
  EXPECT_EQ(r.frames, "surface");
  const MeshSoup after = to_soup(mesh);

  std::map<Vec3, size_t> original;
  for (size_t i = 0; i < before.positions.size(); ++i)
    original[before.positions[i]] = i;
  const SemanticGroup* window = nullptr;
  for (const SemanticGroup& g : after.groups) {
    if (g.name == "window_0007") window = &g;
  }
  ASSERT_NE(window, nullptr);
  size_t strip_faces = 0, component_faces = 0, kept = 0;
  for (size_t f = 0; f < after.triangles.size(); ++f) {
    const bool comp =
        after.face_group[f] != kNone && after.groups[after.face_group[f]].name == "window_0007";
    if (comp) {
      ++component_faces;
      continue;
    }
    ++strip_faces;
    // Every face of the surface lies inside one original triangle (the grid's cells are
    // split by their diagonal from (i, j) to (i+1, j+1)), with interpolated uv.
    const Tri& t = after.triangles[f];
    double cx = 0, cy = 0;
    for (int32_t v : t) {
      cx += after.positions[v][0] / 3;
      cy += after.positions[v][1] / 3;
    }
    const double i0 = std::floor(cx), j0 = std::floor(cy);
    const bool lower =
        (cx - i0) > (cy - j0);  // below the diagonal: triangle (i,j),(i+1,j),(i+1,j+1)
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = after.positions[t[k]];
      EXPECT_EQ(p[2], 0.0);
      const double dx = p[0] - i0, dy = p[1] - j0;
      EXPECT_GE(dx, -1e-12);
      EXPECT_LE(dx, 1 + 1e-12);
      EXPECT_GE(dy, -1e-12);
      EXPECT_LE(dy, 1 + 1e-12);
      EXPECT_TRUE(lower ? dx >= dy - 1e-12 : dy >= dx - 1e-12)
          << "corner outside the original triangle";
      const Vec2& uv = after.texcoords[after.triangle_texcoords[f][k]];
      EXPECT_NEAR(uv[0], p[0] / 12, 1e-12);
      EXPECT_NEAR(uv[1], p[1] / 10, 1e-12);
      if (original.count(p)) {  // an original vertex: position and uv exactly as they were
        ++kept;
        EXPECT_EQ(uv[0], before.positions[original[p]][0] / 12);
        EXPECT_EQ(uv[1], before.positions[original[p]][1] / 10);
      }
    }
  }
  EXPECT_GT(kept, 300u);
  EXPECT_GT(component_faces, 150u);
  // Vertices well away from the window are all still there.
  size_t far_vertices = 0, far_kept = 0;
  for (const Vec3& p : before.positions) {
    if (std::abs(p[0] - 6.3) < 1.5 && std::abs(p[1] - 5.2) < 1.5) continue;
    ++far_vertices;
    far_kept += nearest(after.positions, p) == 0.0;
  }
  EXPECT_EQ(far_kept, far_vertices);
  // One border loop before, one after: the component closed its hole.
  const TopologyReport topo = analyze_topology(after);
  EXPECT_EQ(topo.border_loops, 1u);
  EXPECT_EQ(topo.non_manifold_edges + topo.non_manifold_vertices + topo.inconsistent_edges, 0u);
}

TEST(Fuser, OnAPlaneTheComponentKeepsItsRigidShape) {
  Mesh mesh = wall();
  const std::vector<Component> lib = synth::default_component_library();
  Fuser fuser(mesh, lib);
  ASSERT_EQ(fuser.fuse(window_at(4.5, 4.5), 1).status, ComponentResult::Status::Fused);
  const MeshSoup after = to_soup(mesh);
  // Every library vertex appears rigidly posed (up = +y, normal = +z, so right = +x).
  const MeshSoup& window = lib[0].mesh;
  size_t found = 0;
  for (const Vec3& q : window.positions)
    found += nearest(after.positions, {4.5 + q[0], 4.5 + q[1], q[2]}) < 1e-9;
  EXPECT_EQ(found, window.positions.size());
}

TEST(Fuser, RimVerticesSlideAwayFromNearCrossingsAndTheComponentStaysRigid) {
  // Centre x = 6.01: the rim's bottom and top sides have vertices at x = 6.01, a centimetre
  // from the grid line x = 6, which would cut a 1 cm rim edge and slivers around it.
  Mesh mesh = wall();
  const std::vector<Component> lib = synth::default_component_library();
  Fuser fuser(mesh, lib);
  ASSERT_EQ(fuser.fuse(window_at(6.01, 5.2), 1).status, ComponentResult::Status::Fused);
  const MeshSoup after = to_soup(mesh);
  const auto loops = border_loops(lib[0].mesh);
  ASSERT_EQ(loops.size(), 1u);
  std::vector<bool> on_rim(lib[0].mesh.positions.size(), false);
  for (int32_t v : loops[0])
    on_rim[v] = true;
  size_t slid = 0;
  for (size_t i = 0; i < lib[0].mesh.positions.size(); ++i) {
    const Vec3& q = lib[0].mesh.positions[i];
    const Vec3 expect{6.01 + q[0], 5.2 + q[1], q[2]};
    const double best = nearest(after.positions, expect);
    if (!on_rim[i]) {
      EXPECT_LT(best, 1e-9) << "interior vertex " << i << " moved";
    } else if (best > 1e-9) {
      ++slid;
      EXPECT_LT(best, 0.2 * 0.2 + 1e-9) << "rim vertex " << i << " slid too far";
    }
  }
  EXPECT_GE(slid, 2u);  // the bottom and the top vertex at x = 6.01
  // No rim edge shorter than a fifth of the rim's: the cut made no sliver there.
  size_t short_edges = 0;
  for (size_t f = 0; f < after.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = after.positions[after.triangles[f][k]],
                 &b = after.positions[after.triangles[f][(k + 1) % 3]];
      if (a[2] == 0 && b[2] == 0 && distance(a, b) < 0.02) ++short_edges;
    }
  }
  EXPECT_EQ(short_edges, 0u);
}

// Mean quality of the faces outside `group`, and how many of them there are.
std::pair<double, size_t> surface_quality(const MeshSoup& soup, const std::string& group) {
  double sum = 0;
  size_t n = 0;
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    if (soup.face_group[f] != kNone && soup.groups[soup.face_group[f]].name == group) continue;
    const Tri& t = soup.triangles[f];
    sum += triangle_quality(soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]]);
    ++n;
  }
  return {n > 0 ? sum / static_cast<double>(n) : 0.0, n};
}

TEST(Fuser, Step7RefinesTheStripOfBigTrianglesWithinItsFaceBudget) {
  // 4 m cells, as on a planar photogrammetric façade: cutting a 1.2 m window out of them
  // leaves slivers from the rim to far corners unless step 7 remeshes the strip.
  auto coarse_wall = [] {
    MeshSoup soup = testing::grid_soup(6, 5, true, false);
    for (Vec3& p : soup.positions)
      p = {4 * p[0], 4 * p[1], p[2]};
    Result<Mesh> m = build_mesh(soup);
    EXPECT_TRUE(m.ok());
    return std::move(*m);
  };
  const std::vector<Component> lib = synth::default_component_library();
  std::array<double, 2> quality{};
  for (int refine = 0; refine < 2; ++refine) {
    Mesh mesh = coarse_wall();
    FuseOptions options;
    if (refine == 0) options.strip_face_budget = 0;
    Fuser fuser(mesh, lib, options);
    const ComponentResult r = fuser.fuse(window_at(13.1, 10.3), 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    const MeshSoup after = to_soup(mesh);
    const auto [q, faces] = surface_quality(after, "window_0001");
    quality[refine] = q;
    const size_t strip_faces = r.faces_added - r.component_faces;
    EXPECT_EQ(faces, 60 - r.faces_removed + strip_faces);
    if (refine == 1) {  // the budget: at most 0.4 x the component's faces more than replaced
      EXPECT_LE(strip_faces, r.faces_removed + static_cast<size_t>(0.4 * r.component_faces));
    }
    // The surface keeps its exact plane and texture whichever way it is triangulated.
    for (const Vec3& p : after.positions) {
      if (std::abs(p[0] - 13.1) > 0.7 || std::abs(p[1] - 10.3) > 0.8) {
        EXPECT_EQ(p[2], 0.0);
      }
    }
  }
  std::printf("surface mean quality: %.3f cut only, %.3f refined (original 0.87)\n", quality[0],
              quality[1]);
  EXPECT_GT(quality[1], quality[0] + 0.1);
}

TEST(Fuser, RejectsWhatCannotBeFusedAndSaysWhy) {
  Mesh mesh = wall();
  const size_t faces = mesh.surface().number_of_faces();
  Fuser fuser(mesh, synth::default_component_library());
  auto rejected = [&](Placement p) {
    const ComponentResult r = fuser.fuse(p, 1);
    EXPECT_EQ(r.status, ComponentResult::Status::Rejected) << p.id;
    EXPECT_FALSE(r.reason.empty()) << p.id;
    return r;
  };
  Placement p = window_at(6, 5, "unknown");
  p.component = "skylight";
  const ComponentResult unknown = rejected(p);
  EXPECT_EQ(unknown.failure, Failure::UnknownComponent);
  EXPECT_EQ(unknown.reason, "unknown component 'skylight' (not in the library)");
  p = window_at(6, 5, "far");
  p.centre[2] = 3;
  EXPECT_EQ(rejected(p).failure, Failure::OffTheFacade);
  p = window_at(6, 5, "huge");
  p.width = 40;
  EXPECT_EQ(rejected(p).failure, Failure::AbsurdSize);
  p = window_at(6, 5, "inward");
  p.normal = {0, 0, -1};
  EXPECT_EQ(rejected(p).failure, Failure::NormalIntoTheBuilding);
  p = window_at(6, 5, "nan");
  p.centre[0] = std::nan("");
  EXPECT_EQ(rejected(p).failure, Failure::BadPose);
  p = window_at(6, 5, "edge");
  p.centre = {0.2, 5, 0};  // the rim would leave the wall
  EXPECT_NE(rejected(p).failure, Failure::None);
  EXPECT_EQ(mesh.surface().number_of_faces(), faces);  // nothing changed
  ASSERT_EQ(fuser.fuse(window_at(6, 5, "first"), 1).status, ComponentResult::Status::Fused);
  const ComponentResult second = rejected(window_at(6.5, 5.3, "second"));
  EXPECT_EQ(second.failure, Failure::OverlapsAComponent);
  EXPECT_EQ(second.reason, "overlaps window_0001, fused before");  // names the one there
}

TEST(FuseBuilding, NumbersInstancesPerClassAndGroupsSurfaces) {
  Mesh mesh = wall();
  std::vector<Placement> ps{window_at(3, 3, "a"), window_at(9, 3, "b"), window_at(3, 7, "c")};
  ps[1].component = "door";
  ps[1].height = 2.2;
  ps[1].width = 1.1;
  const BuildingFuseResult r = fuse_building(mesh, ps, synth::default_component_library());
  ASSERT_EQ(r.components.size(), 3u);
  EXPECT_EQ(r.components[0].group, "window_0001");
  EXPECT_EQ(r.components[1].group, "door_0001");
  EXPECT_EQ(r.components[2].group, "window_0002");
  MeshSoup out = to_soup(mesh);
  group_surfaces_by_normal(out);
  std::map<std::string, size_t> faces;
  for (int32_t g : out.face_group)
    faces[out.groups[g].name]++;
  // The test wall lies in z = 0 facing up, so by its normal it is a roof.
  EXPECT_GT(faces["roof"], 100u);
  EXPECT_EQ(faces.count("wall"), 0u);
  EXPECT_GT(faces["window_0002"], 100u);
}

// The benchmarks' closed box building, of about 10k faces, with its grid of windows.
synth::FacadeBlock small_facade_block() {
  synth::FacadeBlockOptions o;
  o.faces = 10000;
  return synth::make_facade_block(o);
}

// The benchmarks' input: every window of the closed box fuses, and the box stays closed.
TEST(FuseBuilding, FusesEveryWindowOfTheFacadeBlockAndKeepsItClosed) {
  const synth::FacadeBlock block = small_facade_block();
  Result<Mesh> mesh = build_mesh(block.mesh);
  ASSERT_TRUE(mesh.ok());
  const BuildingFuseResult r =
      fuse_building(*mesh, block.placements, synth::default_component_library());
  ASSERT_EQ(r.components.size(), block.placements.size());
  for (const ComponentResult& c : r.components)
    EXPECT_EQ(c.status, ComponentResult::Status::Fused) << c.id << ": " << c.reason;
  const TopologyReport t = analyze_topology(to_soup(*mesh));
  EXPECT_EQ(t.border_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
}

}  // namespace
}  // namespace semanticmesh::fusion

namespace semanticmesh::fusion {
namespace {

// The surface as a set of triangles (corner positions and texture coordinates, each
// triangle from its smallest corner on), so two meshes compare whatever their indices.
std::multiset<std::array<double, 15>> surface_of(const Mesh& mesh) {
  const MeshSoup s = to_soup(mesh);
  std::multiset<std::array<double, 15>> out;
  for (size_t f = 0; f < s.triangles.size(); ++f) {
    int first = 0;
    for (int k = 1; k < 3; ++k) {
      if (s.positions[s.triangles[f][k]] < s.positions[s.triangles[f][first]]) first = k;
    }
    std::array<double, 15> t{};
    for (int k = 0; k < 3; ++k) {
      const int c = (first + k) % 3;
      const Vec3& p = s.positions[s.triangles[f][c]];
      const int32_t tc = f < s.triangle_texcoords.size() ? s.triangle_texcoords[f][c] : kNone;
      const Vec2 uv = tc == kNone ? Vec2{-1, -1} : s.texcoords[tc];
      t[5 * k] = p[0], t[5 * k + 1] = p[1], t[5 * k + 2] = p[2];
      t[5 * k + 3] = uv[0], t[5 * k + 4] = uv[1];
    }
    out.insert(t);
  }
  return out;
}

// An exception inside any step of one component's fusion (a CGAL precondition, an
// allocation that fails) rolls the component back and reports it failed; the next
// placement fuses as if nothing had happened. Thrown in "stitch" and "validate", the
// faces are already out of the mesh: this is the rollback itself, tested directly.
TEST(Fuser, AnExceptionInAnyStepRollsTheComponentBackAndTheBuildingGoesOn) {
  for (const char* failing :
       {"pose", "locate", "patch", "split rim", "deform", "stitch", "validate"}) {
    SCOPED_TRACE(failing);
    Mesh mesh = wall();
    const auto before = surface_of(mesh);
    FuseOptions o;
    bool armed = true;
    o.on_step = [&](const char* step) {
      if (armed && std::string(step) == failing) {
        if (std::string(step) == "validate") throw std::bad_alloc();
        throw std::runtime_error(std::string("injected in ") + step);
      }
    };
    Fuser fuser(mesh, synth::default_component_library(), o);
    const ComponentResult r = fuser.fuse(window_at(6.3, 5.2, "a"), 1);
    EXPECT_EQ(r.status, ComponentResult::Status::Failed);
    EXPECT_EQ(r.failure, Failure::InternalError);
    EXPECT_NE(r.reason.find("rolled back"), std::string::npos) << r.reason;
    EXPECT_EQ(r.reason.find("could not restore"), std::string::npos) << r.reason;
    EXPECT_EQ(surface_of(mesh), before);  // the very same surface, uv included
    const TopologyReport t = analyze_topology(to_soup(mesh));
    EXPECT_EQ(t.border_loops, 1u);
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.isolated_vertices, 0u);
    armed = false;
    EXPECT_EQ(fuser.fuse(window_at(6.3, 5.2, "b"), 2).status, ComponentResult::Status::Fused);
  }
}

// Nothing collides, whatever part of the building it would meet: a balcony whose slab
// reaches the wall across a narrow courtyard is refused, though that wall is no face of
// its patch; the same balcony with room in front of it fuses.
TEST(Fuser, AComponentThatWouldCutAnotherPartOfTheBuildingIsRolledBack) {
  for (const double gap : {0.8, 3.0}) {
    SCOPED_TRACE(gap);
    // The wall of grid_soup (z = 0, facing +z) and, across the courtyard, a second wall
    // at z = gap facing it (-z).
    MeshSoup soup = testing::grid_soup(12, 10, true, false);
    const auto n = static_cast<int32_t>(soup.positions.size());
    const size_t faces = soup.triangles.size();
    for (int32_t i = 0; i < n; ++i) {
      Vec3 p = soup.positions[i];
      p[2] = gap;
      soup.positions.push_back(p);
    }
    for (size_t f = 0; f < faces; ++f) {
      const Tri t = soup.triangles[f];
      soup.add_triangle({t[0] + n, t[2] + n, t[1] + n}, soup.face_material[f]);
    }
    Result<Mesh> mesh = build_mesh(soup);
    ASSERT_TRUE(mesh.ok());
    const auto before = surface_of(*mesh);
    Placement balcony = window_at(6, 4, "balcony");
    balcony.component = "balcony";
    balcony.width = 2.4;
    balcony.height = 1.2;
    Fuser fuser(*mesh, synth::default_component_library());
    const ComponentResult r = fuser.fuse(balcony, 1);
    if (gap < 1.2) {  // the slab reaches 1.2 m out
      EXPECT_EQ(r.status, ComponentResult::Status::Failed);
      EXPECT_EQ(r.failure, Failure::CutsTheBuilding);
      EXPECT_EQ(r.reason, "validation: the component cuts the surface");  // names what
      EXPECT_EQ(surface_of(*mesh), before);
    } else {
      EXPECT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    }
  }
}

// A thousand placements of every kind at random on a closed, noisy building: sizes from
// 1 cm to 30 m (log-uniform), any normal, any up, centres on, near and off the surface,
// overlapping at will. Every one is reported with a status (and a kind of failure and a
// reason unless fused);
// the building stays closed and manifold and gains no self-intersection.
TEST(FuseBuilding, AThousandRandomPlacementsLeaveTheBuildingClosedAndUncut) {
  const synth::FacadeBlock block = small_facade_block();
  Result<Mesh> mesh = build_mesh(block.mesh);
  ASSERT_TRUE(mesh.ok());
  ASSERT_TRUE(find_self_intersections(block.mesh).face_pairs.empty());
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> unit(0, 1);
  const auto unit_vector = [&] {
    const double z = 2 * unit(rng) - 1, a = 2 * 3.141592653589793 * unit(rng);
    const double r = std::sqrt(1 - z * z);
    return Vec3{r * std::cos(a), r * std::sin(a), z};
  };
  const char* names[] = {"window", "door", "balcony", "cornice"};
  std::vector<Placement> placements;
  for (int i = 0; i < 1000; ++i) {
    // Start from a window of the grid (on the wall), then disturb everything.
    Placement p = block.placements[static_cast<size_t>(i) % block.placements.size()];
    p.id = "r" + std::to_string(i);
    p.building = "block";
    p.component = names[i % 4];
    // Half of them of any size; the other half of sizes the library takes (0.4-3 m), so
    // many fuse and overlap one another.
    const auto size = [&] {
      return i % 2 == 0 ? std::exp(std::log(0.01) + unit(rng) * (std::log(30.0) - std::log(0.01)))
                        : 0.4 + 2.6 * unit(rng);
    };
    p.width = size();
    p.height = size();
    for (int k = 0; k < 3; ++k)
      p.centre[k] += (unit(rng) - 0.5) * (i % 4 == 0 ? 8.0 : 1.0);
    if (i % 3 == 0) p.normal = unit_vector();
    if (i % 5 == 0) p.up = unit_vector();
    placements.push_back(p);
  }
  BuildingFuseOptions options;
  options.building = "block";  // every placement is this building's, however far off
  const BuildingFuseResult r =
      fuse_building(*mesh, placements, synth::default_component_library(), options);
  ASSERT_EQ(r.components.size(), placements.size());
  std::map<std::string, size_t> status, failures;
  for (const ComponentResult& c : r.components) {
    ++status[status_name(c.status)];
    ++failures[failure_name(c.failure)];
    const bool fused = c.status == ComponentResult::Status::Fused;
    EXPECT_EQ(c.failure == Failure::None, fused) << c.id << ": " << c.reason;
    EXPECT_EQ(c.reason.empty(), fused) << c.id;
  }
  std::printf("1000 random placements: %zu fused, %zu rejected, %zu failed\n", status["fused"],
              status["rejected"], status["failed"]);
  for (const auto& [kind, count] : failures)
    std::printf("  %4zu %s\n", count, kind.c_str());
  EXPECT_GT(status["fused"], 0u);
  const MeshSoup out = to_soup(*mesh);
  const TopologyReport t = analyze_topology(out);
  EXPECT_EQ(t.border_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u);
  EXPECT_EQ(find_self_intersections(out).face_pairs.size(), 0u);
}

// Any library rim: a panel whose rim is its four corners, two triangles with two rim
// edges each, and a door of a single fan (every face on the rim). The rim's split puts
// new vertices on several edges of one face; the component still closes the hole.
TEST(Fuser, ComponentsWhoseFacesHaveSeveralRimEdgesFuseClosed) {
  Component panel;
  panel.spec = {"panel", SemanticClass::Window, 1.2, 1.4, 0, "panel.obj"};
  panel.mesh.positions = {{-0.6, -0.7, 0}, {0.6, -0.7, 0}, {0.6, 0.7, 0}, {-0.6, 0.7, 0}};
  panel.mesh.add_triangle({0, 1, 2});
  panel.mesh.add_triangle({0, 2, 3});
  Component fan;
  fan.spec = {"fan", SemanticClass::Door, 1.2, 1.4, 0.1, "fan.obj"};
  fan.mesh.positions = {
      {-0.6, -0.7, 0}, {0.6, -0.7, 0}, {0.6, 0.7, 0}, {-0.6, 0.7, 0}, {0, 0, -0.1}};
  for (int32_t k = 0; k < 4; ++k)
    fan.mesh.add_triangle({k, (k + 1) % 4, 4});
  for (const Component& c : {panel, fan}) {
    SCOPED_TRACE(c.spec.name);
    Mesh mesh = wall();
    Fuser fuser(mesh, {c});
    Placement p = window_at(6.3, 5.2);
    p.component = c.spec.name;
    const ComponentResult r = fuser.fuse(p, 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    const MeshSoup out = to_soup(mesh);
    const TopologyReport t = analyze_topology(out);
    EXPECT_EQ(t.border_loops, 1u);  // the wall's own outline only
    EXPECT_EQ(t.border_edges, 44u);
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u);
    const MeshSoup group = extract_group(out, r.group);
    const TopologyReport g = analyze_topology(group);
    EXPECT_EQ(g.components, 1u);
    EXPECT_EQ(g.border_loops, 1u);
    // More faces than the library's: its rim was split where the wall's edges cross it.
    EXPECT_GT(group.face_count(), c.mesh.face_count());
  }
}

// The library rim resampled to the local edge length: a wall of 5 cm cells left of x = 0
// and of columns 40 cm wide right of it (rows 5 cm high everywhere, so the mesh is
// conforming and the rim's vertical sides cross a row every 5 cm). A panel whose rim is
// its four corners straddles x = 0: its top and bottom cross a column line only every
// 40 cm on the right. The median edge of the faces it runs over is 5 cm, so no stretch
// of the fused rim is longer than 7.5 cm; unresampled, the right halves' were 20-40 cm.
// Placed so that its top and bottom run along rows, the rim takes the rows' edges as
// they are (40 cm on the right: a point on such an edge would be a rounding error off
// it). Both placements fuse closed (the second was refused before: the CDT's hull along
// the straight outline of such a region made slivers that passed for strip).
TEST(Fuser, ACoarseLibraryRimIsResampledToTheLocalEdgeLength) {
  MeshSoup soup;
  std::vector<double> xs;
  for (int i = 0; i <= 60; ++i)
    xs.push_back(-3.0 + 0.05 * i);
  for (int i = 1; i <= 8; ++i)
    xs.push_back(0.4 * i);
  const int rows = 80;
  for (int j = 0; j <= rows; ++j) {
    for (double x : xs)
      soup.positions.push_back({x, -2.0 + 0.05 * j, 0.0});
  }
  const auto cols = static_cast<int32_t>(xs.size());
  const auto id = [&](int32_t i, int32_t j) { return j * cols + i; };
  for (int32_t j = 0; j < rows; ++j) {
    for (int32_t i = 0; i + 1 < cols; ++i) {
      soup.add_triangle({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      soup.add_triangle({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  Result<Mesh> built = build_mesh(soup);
  ASSERT_TRUE(built.ok());
  const Mesh wall_mesh = std::move(*built);
  Component panel;
  panel.spec = {"panel", SemanticClass::Window, 1.2, 1.4, 0, "panel.obj"};
  panel.mesh.positions = {{-0.6, -0.7, 0}, {0.6, -0.7, 0}, {0.6, 0.7, 0}, {-0.6, 0.7, 0}};
  panel.mesh.add_triangle({0, 1, 2});
  panel.mesh.add_triangle({0, 2, 3});
  for (const double y : {0.03, 0.0}) {
    SCOPED_TRACE(y);
    Mesh mesh = wall_mesh;
    Fuser fuser(mesh, {panel});
    Placement p = window_at(0.02, y);
    p.component = "panel";
    const ComponentResult r = fuser.fuse(p, 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    EXPECT_TRUE(r.intact);
    const MeshSoup out = to_soup(mesh);
    const TopologyReport t = analyze_topology(out);
    EXPECT_EQ(t.border_loops, 1u);  // the wall's own outline only
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u);
    // The fused rim: the component's border edges.
    const MeshSoup group = extract_group(out, r.group);
    std::map<std::pair<int32_t, int32_t>, int> uses;
    for (const Tri& f : group.triangles) {
      for (int i = 0; i < 3; ++i)
        ++uses[{std::min(f[i], f[(i + 1) % 3]), std::max(f[i], f[(i + 1) % 3])}];
    }
    double longest = 0;
    size_t rim_edges = 0;
    for (const auto& [e, n] : uses) {
      if (n != 1) continue;
      ++rim_edges;
      longest = std::max(longest, distance(group.positions[e.first], group.positions[e.second]));
    }
    if (y == 0.0) {
      EXPECT_NEAR(longest, 0.4, 1e-9);  // a row's edge in a 40 cm column
    } else {
      EXPECT_LE(longest, 1.5 * 0.05 + 1e-9);
      EXPECT_GE(rim_edges, static_cast<size_t>(2 * (1.2 + 1.4) / 0.075));
    }
  }
}

// k(Q) means intact: a window placed 3 cm in front of the wall has its rim pulled onto
// the wall, so its shape leaves the posed library shape by 3 cm - within a quarter of
// its size (intact), but not within 1 cm (fused, yet damaged: alpha counts it as 0).
TEST(Fuser, AComponentPulledOutOfShapeCountsAsDamaged) {
  for (const double share : {0.25, 0.01}) {
    SCOPED_TRACE(share);
    Mesh mesh = wall();
    FuseOptions o;
    o.intact_share = share;
    Fuser fuser(mesh, synth::default_component_library(), o);
    Placement p = window_at(6.3, 5.2);
    p.centre[2] = 0.03;
    const ComponentResult r = fuser.fuse(p, 1);
    ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
    EXPECT_NEAR(r.shape_deviation, 0.03, 0.002);
    EXPECT_EQ(r.intact, share > 0.1);
  }
}

}  // namespace
}  // namespace semanticmesh::fusion
