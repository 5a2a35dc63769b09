// The two peer methods the benchmarks time: the exact Boolean (CGAL corefinement) and the
// level-set CSG (OpenVDB), on a closed box building with windows on its walls.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <tuple>

#include "failure_printer.hpp"
#include "semanticmesh/baselines/boolean.hpp"
#include "semanticmesh/baselines/solid.hpp"
#include "semanticmesh/baselines/voxel.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/synth/components.hpp"

namespace semanticmesh::baselines {
namespace {

constexpr double kX = 12, kY = 10, kZ = 8, kCell = 0.5;

// Texture coordinates linear in position on every side, so an interpolated one can be
// checked against the formula.
Vec2 uv_at(const Vec3& p) {
  return {(p[0] + p[1]) / 22, p[2] / 8};
}

// The 12 x 10 x 8 m box [0,12] x [0,10] x [0,8] on a 0.5 m grid, outward, sides grouped
// wall / roof / ground, one shared vertex per grid point; without the floor when asked.
MeshSoup box(bool floor = true) {
  MeshSoup m;
  std::map<std::tuple<int, int, int>, int32_t> vertex;
  auto at = [&](int i, int j, int k) {
    auto [it, fresh] = vertex.try_emplace({i, j, k}, static_cast<int32_t>(m.positions.size()));
    if (fresh) {
      m.positions.push_back({i * kCell, j * kCell, k * kCell});
      m.texcoords.push_back(uv_at(m.positions.back()));
    }
    return it->second;
  };
  const int nx = static_cast<int>(kX / kCell), ny = static_cast<int>(kY / kCell),
            nz = static_cast<int>(kZ / kCell);
  // A side: origin o (grid units), axes u and v with u x v outward, nu x nv cells.
  auto side = [&](std::array<int, 3> o, std::array<int, 3> u, int nu, std::array<int, 3> v, int nv,
                  const char* group) {
    const int32_t g = m.group_index(group);
    auto p = [&](int a, int b) {
      return at(o[0] + a * u[0] + b * v[0], o[1] + a * u[1] + b * v[1], o[2] + a * u[2] + b * v[2]);
    };
    for (int a = 0; a < nu; ++a) {
      for (int b = 0; b < nv; ++b) {
        const int32_t p00 = p(a, b), p10 = p(a + 1, b), p11 = p(a + 1, b + 1), p01 = p(a, b + 1);
        m.add_triangle({p00, p10, p11}, kNone, g, {p00, p10, p11});
        m.add_triangle({p00, p11, p01}, kNone, g, {p00, p11, p01});
      }
    }
  };
  side({nx, 0, 0}, {0, 1, 0}, ny, {0, 0, 1}, nz, "wall");              // x = 12, +x
  side({0, 0, 0}, {0, 0, 1}, nz, {0, 1, 0}, ny, "wall");               // x = 0, -x
  side({0, ny, 0}, {0, 0, 1}, nz, {1, 0, 0}, nx, "wall");              // y = 10, +y
  side({0, 0, 0}, {1, 0, 0}, nx, {0, 0, 1}, nz, "wall");               // y = 0, -y
  side({0, 0, nz}, {1, 0, 0}, nx, {0, 1, 0}, ny, "roof");              // z = 8, +z
  if (floor) side({0, 0, 0}, {0, 1, 0}, ny, {1, 0, 0}, nx, "ground");  // z = 0, -z
  return m;
}

const Component& window_component() {
  static const std::vector<Component> library = synth::default_component_library();
  for (const Component& c : library) {
    if (c.spec.name == "window") return c;
  }
  throw std::logic_error("no window in the default library");
}

// The default window at standard size on the wall x = 12 (or y = 0), rim in the wall.
Placement window_on_east(double y, double z, const std::string& id = "w1") {
  Placement p;
  p.id = id;
  p.component = "window";
  p.centre = {kX, y, z};
  p.normal = {1, 0, 0};
  p.up = {0, 0, 1};
  p.width = window_component().spec.width;
  p.height = window_component().spec.height;
  return p;
}
Placement window_on_south(double x, double z, const std::string& id = "w2") {
  Placement p = window_on_east(0, z, id);
  p.centre = {x, 0, z};
  p.normal = {0, -1, 0};
  return p;
}

// The volume the window adds to the wall (negative: its recess), from the library mesh
// alone: with the rim in z = 0, the divergence theorem over (0, 0, z) gives
// sum over faces of (area projected on z = 0, signed) x (mean z).
double window_volume() {
  const MeshSoup& m = window_component().mesh;
  double v = 0;
  for (const Tri& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    const double area = 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
    v += area * (a[2] + b[2] + c[2]) / 3;
  }
  return v;
}

double area(const MeshSoup& m) {
  double s = 0;
  for (size_t f = 0; f < m.triangles.size(); ++f)
    s += triangle_area(m, f);
  return s;
}

void expect_closed(const MeshSoup& m) {
  const TopologyReport t = analyze_topology(m);
  EXPECT_EQ(t.border_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
}

// The component's group holds the posed window, all of it and nothing else.
void expect_whole_window(const MeshSoup& result, const std::string& group, const Placement& p) {
  const MeshSoup faces = fusion::extract_group(result, group);
  ASSERT_GT(faces.face_count(), 0u) << group;
  fusion::Attempt<PosedSolids> s = posed_solids(window_component(), p);
  ASSERT_TRUE(s);
  EXPECT_NEAR(area(faces), area(s->surface), 1e-9) << group;
  const fusion::HausdorffOptions fine{0.01};
  EXPECT_LT(fusion::hausdorff_distance(faces, s->surface, fine), 1e-9) << group;
}

TEST(Solids, AreClosedOutwardAndGlueAlongTheWallsBehindTheRim) {
  const Placement p = window_on_east(5.1, 4.2);
  fusion::Attempt<PosedSolids> s = posed_solids(window_component(), p);
  ASSERT_TRUE(s) << s.problem.message;
  expect_closed(s->closed);
  expect_closed(s->cut);
  EXPECT_NEAR(s->z_min, -0.12, 1e-12);
  EXPECT_NEAR(s->z_max, 0.05, 1e-12);
  EXPECT_NEAR(s->back, 0.12 + SolidOptions{}.back_margin, 1e-12);
  const double w = window_component().spec.width, h = window_component().spec.height;
  // closed: the prism behind the rim plus what the window adds; cut: the whole prism.
  EXPECT_NEAR(enclosed_volume(s->closed), w * h * s->back + window_volume(), 1e-9);
  EXPECT_NEAR(enclosed_volume(s->cut), w * h * (s->back + s->front), 1e-9);
  EXPECT_EQ(s->rim.size(), 2u * (6 + 7));  // 0.2 m steps round a 1.2 x 1.4 m rim
}

TEST(Solids, RejectAnAbsurdPoseWithTheFusionsReason) {
  Placement p = window_on_east(5, 4);
  p.width = 100;
  fusion::Attempt<PosedSolids> s = posed_solids(window_component(), p);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.problem.failure, fusion::Failure::AbsurdSize) << s.problem.message;
}

TEST(Boolean, FusesAWindowIntoAClosedBoxExactly) {
  const MeshSoup building = box();
  const double box_volume = kX * kY * kZ;
  ASSERT_NEAR(enclosed_volume(building), box_volume, 1e-9);
  BooleanFuser fuser(building, synth::default_component_library());
  ASSERT_EQ(fuser.problem(), "");
  const Placement p = window_on_east(5.1, 4.2);
  const BaselineResult r = fuser.fuse(p, 7);
  ASSERT_EQ(r.status, BaselineResult::Status::Fused) << r.reason;
  EXPECT_EQ(r.group, "window_0007");
  EXPECT_EQ(r.faces_before, building.face_count());
  EXPECT_EQ(r.faces_after, fuser.face_count());
  EXPECT_GT(r.seconds, 0);

  const MeshSoup result = fuser.mesh();
  EXPECT_EQ(check_invariants(result), "");
  EXPECT_EQ(result.face_count(), r.faces_after);
  expect_closed(result);
  // Exact arithmetic: the box minus the recess, up to the rounding of the volume sum.
  EXPECT_NEAR(enclosed_volume(result), box_volume + window_volume(), 1e-8);
  expect_whole_window(result, "window_0007", p);
  EXPECT_EQ(r.component_faces, fusion::extract_group(result, "window_0007").face_count());

  // Everything else is the building's: its groups, and texture coordinates that still
  // follow the building's (linear) ones on the faces the Boolean split.
  size_t walls = 0;
  for (size_t f = 0; f < result.face_count(); ++f) {
    const int32_t g = result.face_group[f];
    ASSERT_NE(g, kNone);
    if (result.groups[g].name == "window_0007") {
      EXPECT_EQ(result.triangle_texcoords[f][0], kNone);
      continue;
    }
    walls += result.groups[g].name == "wall";
    for (int k = 0; k < 3; ++k) {
      const int32_t t = result.triangle_texcoords[f][k];
      ASSERT_NE(t, kNone);
      const Vec2 expect = uv_at(result.positions[result.triangles[f][k]]);
      EXPECT_NEAR(result.texcoords[t][0], expect[0], 1e-12);
      EXPECT_NEAR(result.texcoords[t][1], expect[1], 1e-12);
    }
  }
  EXPECT_GT(walls, 0u);
}

TEST(Boolean, EditsAccumulateAndFailuresLeaveTheBuildingAsItWas) {
  const MeshSoup building = box();
  BooleanFuser fuser(building, synth::default_component_library());
  const Placement a = window_on_east(5.1, 4.2, "a"), b = window_on_south(3.3, 2.6, "b");
  const BaselineResult ra = fuser.fuse(a, 1);
  ASSERT_EQ(ra.status, BaselineResult::Status::Fused) << ra.reason;

  Placement unknown = a;
  unknown.component = "chimney";
  const BaselineResult ru = fuser.fuse(unknown, 2);
  EXPECT_EQ(ru.status, BaselineResult::Status::Failed);
  EXPECT_EQ(ru.failure, fusion::Failure::UnknownComponent);
  EXPECT_EQ(ru.reason, "unknown component 'chimney' (not in the library)");  // the fusion's
  Placement absurd = b;
  absurd.height = 0.01;
  const BaselineResult rs = fuser.fuse(absurd, 2);
  EXPECT_EQ(rs.status, BaselineResult::Status::Failed);
  EXPECT_EQ(rs.failure, fusion::Failure::AbsurdSize) << rs.reason;
  EXPECT_EQ(fuser.face_count(), ra.faces_after);

  const BaselineResult rb = fuser.fuse(b, 2);
  ASSERT_EQ(rb.status, BaselineResult::Status::Fused) << rb.reason;
  EXPECT_EQ(rb.faces_before, ra.faces_after);
  const MeshSoup result = fuser.mesh();
  expect_closed(result);
  EXPECT_NEAR(enclosed_volume(result), kX * kY * kZ + 2 * window_volume(), 1e-8);
  expect_whole_window(result, "window_0001", a);
  expect_whole_window(result, "window_0002", b);
}

// A point no face uses (an OBJ keeps those of faces a repair dropped) is no part of the
// volume: the box still bounds one. CGAL's volume test read the face of each vertex's
// halfedge and crashed on such a point before it was left out.
TEST(Boolean, APointNoFaceUsesDoesNotStopTheVolumeTest) {
  MeshSoup building = box();
  building.positions.push_back({30, 30, 30});
  BooleanFuser fuser(building, synth::default_component_library());
  EXPECT_EQ(fuser.problem(), "");
}

TEST(Boolean, AnOpenBuildingFailsUntilItsHolesAreClosed) {
  const MeshSoup open = box(false);
  {
    BooleanFuser fuser(open, synth::default_component_library());
    const BaselineResult r = fuser.fuse(window_on_east(5.1, 4.2), 1);
    EXPECT_EQ(fuser.problem(), r.reason);  // every fuse fails with the building's problem
    EXPECT_EQ(r.status, BaselineResult::Status::Failed);
    EXPECT_EQ(r.failure, fusion::Failure::BuildingNotAVolume);
    EXPECT_NE(r.reason.find("it is open (88 border edges in 1 loops"), std::string::npos)
        << r.reason;  // says how
    EXPECT_EQ(fuser.mesh().face_count(), open.face_count());
  }
  Result<HoleFilling> closed = close_holes(open);
  ASSERT_TRUE(closed.ok());
  EXPECT_EQ(closed->holes, 1u);
  EXPECT_EQ(closed->holes_filled, 1u);
  EXPECT_EQ(closed->faces_added, 86u);  // an 88-gon, no new vertex
  EXPECT_EQ(closed->soup.positions.size(), open.positions.size());
  expect_closed(closed->soup);
  EXPECT_NEAR(enclosed_volume(closed->soup), kX * kY * kZ, 1e-9);

  BooleanFuser fuser(closed->soup, synth::default_component_library());
  EXPECT_EQ(fuser.problem(), "");
  const BaselineResult r = fuser.fuse(window_on_east(5.1, 4.2), 1);
  ASSERT_EQ(r.status, BaselineResult::Status::Fused) << r.reason;
  EXPECT_NEAR(enclosed_volume(fuser.mesh()), kX * kY * kZ + window_volume(), 1e-8);
}

TEST(Baselines, BadNumbersAreFailuresWithAReason) {
  Placement nan = window_on_east(5.1, 4.2);
  nan.centre[1] = std::nan("");
  MeshSoup broken = box();
  broken.positions[0][2] = std::numeric_limits<double>::infinity();
  BooleanFuser boolean(box(), synth::default_component_library());
  const BaselineResult r = boolean.fuse(nan, 1);
  EXPECT_EQ(r.status, BaselineResult::Status::Failed);
  EXPECT_EQ(r.failure, fusion::Failure::BadPose);
  EXPECT_EQ(r.reason, "the pose has a non-finite number");  // the fusion's
  const Placement window = window_on_east(5.1, 4.2);
  const BaselineResult rb = BooleanFuser(broken, {}).fuse(window, 1);
  EXPECT_EQ(rb.failure, fusion::Failure::BuildingNotAVolume);
  EXPECT_NE(rb.reason.find("non-finite coordinate"), std::string::npos) << rb.reason;
  VoxelOptions o;
  o.voxel_size = 0.2;
  VoxelFuser voxel(box(), synth::default_component_library(), o);
  EXPECT_EQ(voxel.fuse(nan, 1).failure, fusion::Failure::BadPose);
  const BaselineResult rv = VoxelFuser(broken, {}, o).fuse(window, 1);
  EXPECT_EQ(rv.failure, fusion::Failure::BuildingNotAVolume);
  EXPECT_NE(rv.reason.find("non-finite coordinate"), std::string::npos) << rv.reason;
}

TEST(Boolean, CloseHolesRefusesANonManifoldSoup) {
  MeshSoup m = box();
  m.add_triangle(m.triangles[0]);  // a third face on three edges
  EXPECT_FALSE(close_holes(m).ok());
}

TEST(Voxel, FusesAWindowWithinAVoxelOfTheExactResult) {
  const MeshSoup building = box();
  BooleanFuser exact(building, synth::default_component_library());
  const Placement p = window_on_east(5.1, 4.2);
  ASSERT_EQ(exact.fuse(p, 1).status, BaselineResult::Status::Fused);
  const MeshSoup reference = exact.mesh();

  std::map<double, size_t> faces;
  for (double h : {0.2, 0.1}) {
    VoxelOptions o;
    o.voxel_size = h;
    VoxelFuser fuser(building, synth::default_component_library(), o);
    ASSERT_EQ(fuser.problem(), "");
    EXPECT_GT(fuser.level_set_seconds(), 0);
    const size_t initial = fuser.face_count();
    const BaselineResult r = fuser.fuse(p, 1);
    ASSERT_EQ(r.status, BaselineResult::Status::Fused) << r.reason;
    EXPECT_EQ(r.group, "window_0001");
    EXPECT_EQ(r.faces_before, initial);
    EXPECT_EQ(r.faces_after, fuser.face_count());
    const MeshSoup result = fuser.mesh();
    EXPECT_EQ(check_invariants(result), "");
    expect_closed(result);
    // Rounded box edges, a blurred window: off by a hundredth of a voxel over the surface
    // (measured: 0.07 m³ at 0.2 m, 0.008 m³ at 0.1 m, against 1.2 and 0.6 allowed).
    EXPECT_NEAR(enclosed_volume(result), enclosed_volume(reference), 0.01 * area(reference) * h)
        << h;
    const fusion::HausdorffOptions samples{h / 2};
    // Every voxel face lies within a voxel of the exact surface (measured 0.114 m at 0.2,
    // 0.078 m at 0.1); the exact surface's window recess and frame, finer than a voxel,
    // are farther from the voxel one (0.13 m at both sizes).
    EXPECT_LT(fusion::one_sided_hausdorff(result, reference, samples), h) << h;
    EXPECT_LT(fusion::hausdorff_distance(result, reference, samples), 2 * h) << h;
    // The faces told to be the window's lie within a voxel of the posed window.
    const MeshSoup window = fusion::extract_group(result, "window_0001");
    EXPECT_GT(window.face_count(), 10u) << h;
    fusion::Attempt<PosedSolids> s = posed_solids(window_component(), p);
    EXPECT_LT(fusion::one_sided_hausdorff(window, s->surface, samples), h) << h;
    faces[h] = result.face_count();
  }
  // Half the voxel, about four times the faces.
  EXPECT_GT(faces[0.1], 3 * faces[0.2]);
  EXPECT_LT(faces[0.1], 5 * faces[0.2]);
}

TEST(Voxel, AnOpenBuildingFailsWithTheReason) {
  VoxelOptions o;
  o.voxel_size = 0.2;
  VoxelFuser fuser(box(false), synth::default_component_library(), o);
  EXPECT_NE(fuser.problem().find("it is open (88 border edges"), std::string::npos)
      << fuser.problem();
  const BaselineResult r = fuser.fuse(window_on_east(5.1, 4.2), 1);
  EXPECT_EQ(r.status, BaselineResult::Status::Failed);
  EXPECT_EQ(r.failure, fusion::Failure::BuildingNotAVolume);
  EXPECT_EQ(r.reason, fuser.problem());
  EXPECT_EQ(fuser.mesh().face_count(), 0u);

  o.voxel_size = -1;
  VoxelFuser bad(box(), synth::default_component_library(), o);
  EXPECT_EQ(bad.fuse(window_on_east(5.1, 4.2), 1).failure, fusion::Failure::BadOptions);
  EXPECT_NE(bad.problem().find("bad voxel options"), std::string::npos);
}

}  // namespace
}  // namespace semanticmesh::baselines
