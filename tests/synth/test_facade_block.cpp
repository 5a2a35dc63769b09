// The benchmarks' box building: closed, outward, the size asked for, windows on the walls.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/synth/facade_block.hpp"

namespace semanticmesh::synth {
namespace {

double signed_volume(const MeshSoup& m) {
  double v = 0;
  for (const Tri& t : m.triangles) {
    const Vec3 &a = m.positions[t[0]], &b = m.positions[t[1]], &c = m.positions[t[2]];
    v += dot(a, cross(b, c)) / 6.0;
  }
  return v;
}

TEST(FacadeBlock, IsAClosedOutwardBoxOfTheSizeAsked) {
  for (size_t faces : {10000u, 100000u}) {
    FacadeBlockOptions o;
    o.faces = faces;
    const FacadeBlock b = make_facade_block(o);
    const int n = static_cast<int>(std::lround(std::sqrt(faces / 12.0)));
    EXPECT_EQ(b.mesh.face_count(), static_cast<size_t>(12 * n * n));
    EXPECT_NEAR(static_cast<double>(b.mesh.face_count()), static_cast<double>(faces), 0.03 * faces);
    EXPECT_EQ(b.mesh.vertex_count(), static_cast<size_t>(6 * n * n + 2));  // Euler: V = F/2 + 2
    const TopologyReport t = analyze_topology(b.mesh);
    EXPECT_EQ(t.border_edges, 0u);
    EXPECT_EQ(t.non_manifold_edges, 0u);
    EXPECT_EQ(t.non_manifold_vertices, 0u);
    EXPECT_EQ(t.inconsistent_edges, 0u);
    EXPECT_EQ(t.components, 1u);
    // Outward: the signed volume is the cube's, give or take the noise on its skin.
    const double side = b.side, cube = side * side * side;
    EXPECT_NEAR(signed_volume(b.mesh), cube, 6 * side * side * 3 * o.noise);
    EXPECT_DOUBLE_EQ(side, n * o.cell);
  }
}

TEST(FacadeBlock, PlacesWindowsOnEveryWallAwayFromCornersRoofAndGround) {
  FacadeBlockOptions o;
  o.faces = 10000;  // 29 cells of 0.35 m: a 10.15 m cube
  const FacadeBlock b = make_facade_block(o);
  // Along a wall: centres from 1.6 m every 2.5 m up to 10.15 - 1.6 -> 3 bays; up: from
  // 1.7 m every 3 m up to 8.45 -> 3 floors; four walls.
  ASSERT_EQ(b.placements.size(), 36u);
  std::set<std::string> ids;
  const double half = b.side / 2;
  for (const Placement& p : b.placements) {
    ids.insert(p.id);
    EXPECT_EQ(p.component, "window");
    EXPECT_DOUBLE_EQ(std::abs(dot(p.centre, p.normal)), half) << p.id;  // on the wall plane
    const Vec3 right = cross(p.up, p.normal);
    EXPECT_LE(std::abs(dot(p.centre, right)) + p.width / 2, half - o.margin + 1e-9) << p.id;
    EXPECT_GE(p.centre[2] - p.height / 2, o.margin - 1e-9) << p.id;
    EXPECT_LE(p.centre[2] + p.height / 2, b.side - o.margin + 1e-9) << p.id;
  }
  EXPECT_EQ(ids.size(), b.placements.size());
}

TEST(FacadeBlock, IsDeterministicAndTheSeedChangesTheNoise) {
  FacadeBlockOptions o;
  o.faces = 2000;
  EXPECT_EQ(make_facade_block(o).mesh, make_facade_block(o).mesh);
  FacadeBlockOptions other = o;
  other.seed = 2;
  EXPECT_NE(make_facade_block(o).mesh.positions, make_facade_block(other).mesh.positions);
}

}  // namespace
}  // namespace semanticmesh::synth
