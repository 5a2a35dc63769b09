// Components across a crease (the paper's section 4.3: "we integrate an elongated
// component along the sharp edges where the façade intersects with the roof"): the
// library's cornice, bent over its edge, fuses on both faces of the eaves and of a
// building's corner; a flat component across the same edge is refused with the reason.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include "failure_printer.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/fuser.hpp"
#include "semanticmesh/mesh/geometry_checks.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/synth/facade_block.hpp"

namespace semanticmesh::fusion {
namespace {

const double kHalfSqrt2 = std::sqrt(0.5);

// A cornice on the edge where the faces with outward normals `first` and `second` meet,
// centred at `at` on the edge: its normal the bisector, its up across the edge towards
// the second face's side of the first (the rim's V: half on each face).
Placement cornice_on_edge(const Vec3& at, const Vec3& first, const Vec3& second,
                          const std::string& id) {
  Placement p;
  p.id = id;
  p.component = "cornice";
  p.centre = at;
  p.normal = scale(add(first, second), kHalfSqrt2);
  p.up = scale(sub(second, first), kHalfSqrt2);
  p.width = 3.0;
  p.height = 0.6 * kHalfSqrt2;  // the library size: 0.3 m on each face
  return p;
}

struct Box {
  synth::FacadeBlock block;
  double half = 0;
};

Box box(double noise) {
  synth::FacadeBlockOptions o;
  o.faces = 10000;
  o.noise = noise;
  Box b{synth::make_facade_block(o), 0};
  b.half = b.block.side / 2;
  return b;
}

// Cornices on the box's four eaves (two on each) and up its four vertical corners.
std::vector<Placement> cornices(const Box& b) {
  const Vec3 walls[4] = {{1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  const Vec3 up{0, 0, 1};
  std::vector<Placement> out;
  for (int w = 0; w < 4; ++w) {
    const Vec3& n = walls[w];
    const Vec3 along{-n[1], n[0], 0};
    for (const double s : {-1.8, 1.8}) {
      const Vec3 at = add(add(scale(n, b.half), scale(along, s)), scale(up, b.block.side));
      out.push_back(cornice_on_edge(at, n, up, "eaves-" + std::to_string(out.size())));
    }
    const Vec3& next = walls[(w + 1) % 4];
    const Vec3 corner =
        add(add(scale(n, b.half), scale(next, b.half)), scale(up, b.block.side / 2));
    out.push_back(cornice_on_edge(corner, n, next, "corner-" + std::to_string(w)));
  }
  return out;
}

TEST(Cornice, FusesOnBothFacesOfTheEavesAndOfTheCornersOfACleanAndANoisyBox) {
  for (const double noise : {0.0, 0.01, 0.03}) {
    SCOPED_TRACE(noise);
    const Box b = box(noise);
    Result<Mesh> mesh = build_mesh(b.block.mesh);
    ASSERT_TRUE(mesh.ok());
    Fuser fuser(*mesh, synth::default_component_library());
    int instance = 0;
    double worst = 0;
    for (const Placement& p : cornices(b)) {
      SCOPED_TRACE(p.id);
      const ComponentResult r = fuser.fuse(p, ++instance);
      ASSERT_EQ(r.status, ComponentResult::Status::Fused) << r.reason;
      EXPECT_TRUE(r.intact) << r.shape_deviation;
      // The rim follows the faces where they are, snapped to their vertices within a
      // fifth of its edge (4 cm; windows on the same box deviate 2.6-4.0 cm): no more.
      worst = std::max(worst, r.shape_deviation);
      EXPECT_LT(r.shape_deviation, 0.06 + 2 * noise);
      EXPECT_EQ(r.frames, "component");
      EXPECT_EQ(r.texture, "library");
      EXPECT_GT(r.faces_removed, 0u);
    }
    std::printf("cornices on a box with %.0f mm noise: worst shape deviation %.1f mm\n",
                1000 * noise, 1000 * worst);
    const MeshSoup out = to_soup(*mesh);
    const TopologyReport t = analyze_topology(out);
    EXPECT_EQ(t.border_edges, 0u);
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices, 0u);
    EXPECT_EQ(t.inconsistent_edges, 0u);
    EXPECT_TRUE(find_self_intersections(out).face_pairs.empty());
  }
}

TEST(Cornice, AFlatComponentAcrossTheEavesIsRefusedWithTheReason) {
  const Box b = box(0.01);
  Result<Mesh> mesh = build_mesh(b.block.mesh);
  ASSERT_TRUE(mesh.ok());
  Fuser fuser(*mesh, synth::default_component_library());
  Placement w;
  w.id = "w";
  w.component = "window";
  w.centre = {b.half, 0, b.block.side - 0.3};  // its top 0.4 m above the eaves
  w.normal = {1, 0, 0};
  w.up = {0, 0, 1};
  w.width = 1.2;
  w.height = 1.4;
  const ComponentResult r = fuser.fuse(w, 1);
  EXPECT_EQ(r.status, ComponentResult::Status::Rejected);
  EXPECT_EQ(r.failure, Failure::CrossesASharpEdge) << r.reason;
  EXPECT_NE(r.reason.find("cornice"), std::string::npos) << r.reason;  // says what would do
}

TEST(Cornice, ACorniceAwayFromAnEdgeIsRefusedWithTheReason) {
  const Box b = box(0.01);
  Result<Mesh> mesh = build_mesh(b.block.mesh);
  ASSERT_TRUE(mesh.ok());
  Fuser fuser(*mesh, synth::default_component_library());
  // In the middle of a wall, posed as if on an edge there; and flat on the wall.
  for (const Vec3& normal : {Vec3{kHalfSqrt2, 0, kHalfSqrt2}, Vec3{1, 0, 0}}) {
    Placement p = cornice_on_edge({b.half, 0, b.block.side / 2}, {1, 0, 0}, {0, 0, 1}, "c");
    p.normal = normal;
    p.up = normal[2] > 0 ? Vec3{-kHalfSqrt2, 0, kHalfSqrt2} : Vec3{0, 0, 1};
    const ComponentResult r = fuser.fuse(p, 1);
    EXPECT_EQ(r.status, ComponentResult::Status::Rejected);
    EXPECT_EQ(r.failure, Failure::RimOffTheSurface) << r.reason;
  }
}

// Cornices posed the way a detector would pose them, then worse. First one on every edge
// of the box with a detector's errors (centre within 5 cm, normal within 3 degrees, size
// within 10%): each fuses. Then 188 more over them, centres up to 0.3 m off, normals up
// to 20 degrees off, sizes 0.5-2x, overlapping at will: each is reported, and the box
// stays closed, manifold and free of intersections.
TEST(Cornice, DetectedCorniceFuseAndTwoHundredDisturbedOnesLeaveTheBoxClosedAndUncut) {
  const Box b = box(0.02);
  Result<Mesh> mesh = build_mesh(b.block.mesh);
  ASSERT_TRUE(mesh.ok());
  const std::vector<Placement> exact = cornices(b);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(-1, 1);
  const double three_degrees = std::tan(3 * 3.141592653589793 / 180) / std::sqrt(3.0);
  std::vector<Placement> placements;
  for (int i = 0; i < 200; ++i) {
    const bool detected = i < static_cast<int>(exact.size());
    const double off = detected ? 0.05 / std::sqrt(3.0) : 0.3;
    const double turn = detected ? three_degrees : 0.35;
    const double size = detected ? std::log2(1.1) : 1.0;
    Placement p = exact[static_cast<size_t>(i) % exact.size()];
    p.id = (detected ? "d" : "c") + std::to_string(i);
    p.building = "box";
    for (double& c : p.centre)
      c += off * unit(rng);
    p.normal = normalized(add(p.normal, {turn * unit(rng), turn * unit(rng), turn * unit(rng)}));
    p.width *= std::exp2(size * unit(rng));
    p.height *= std::exp2(size * unit(rng));
    placements.push_back(p);
  }
  BuildingFuseOptions options;
  options.building = "box";
  const BuildingFuseResult r =
      fuse_building(*mesh, placements, synth::default_component_library(), options);
  ASSERT_EQ(r.components.size(), placements.size());
  std::map<std::string, size_t> failures;
  size_t fused = 0;
  for (const ComponentResult& c : r.components) {
    fused += c.status == ComponentResult::Status::Fused;
    if (c.id[0] == 'd') {
      EXPECT_EQ(c.status, ComponentResult::Status::Fused) << c.id << ": " << c.reason;
    }
    if (c.status != ComponentResult::Status::Fused) {
      EXPECT_NE(c.failure, Failure::None) << c.id;
      EXPECT_FALSE(c.reason.empty()) << c.id;
    }
    ++failures[failure_name(c.failure)];
  }
  std::printf("200 disturbed cornices: %zu fused\n", fused);
  for (const auto& [kind, count] : failures)
    std::printf("  %4zu %s\n", count, kind.c_str());
  const MeshSoup out = to_soup(*mesh);
  const TopologyReport t = analyze_topology(out);
  EXPECT_EQ(t.border_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u);
  EXPECT_TRUE(find_self_intersections(out).face_pairs.empty());
}

}  // namespace
}  // namespace semanticmesh::fusion
