#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "semanticmesh/fusion/hausdorff.hpp"
#include "test_support.hpp"

namespace semanticmesh::fusion {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

MeshSoup transformed(MeshSoup soup, double scale, const Vec3& shift) {
  for (Vec3& p : soup.positions) {
    for (int k = 0; k < 3; ++k)
      p[k] = p[k] * scale + shift[k];
  }
  return soup;
}

// A UV sphere of radius 1 at the origin: two poles, stacks - 1 rings of `slices` vertices.
// Convex and inscribed in the unit sphere, so scaling it by s moves every vertex by s - 1
// and no point of it by more.
MeshSoup uv_sphere(int stacks, int slices) {
  MeshSoup s;
  s.positions.push_back({0, 0, 1});
  for (int k = 1; k < stacks; ++k) {
    const double theta = std::numbers::pi * k / stacks;
    for (int i = 0; i < slices; ++i) {
      const double phi = 2 * std::numbers::pi * i / slices;
      s.positions.push_back(
          {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)});
    }
  }
  s.positions.push_back({0, 0, -1});
  const int32_t south = static_cast<int32_t>(s.positions.size() - 1);
  auto ring = [slices](int k, int i) {
    return static_cast<int32_t>(1 + (k - 1) * slices + i % slices);
  };
  for (int i = 0; i < slices; ++i) {
    s.add_triangle({0, ring(1, i), ring(1, i + 1)});
    for (int k = 1; k + 1 < stacks; ++k) {
      s.add_triangle({ring(k, i), ring(k + 1, i), ring(k + 1, i + 1)});
      s.add_triangle({ring(k, i), ring(k + 1, i + 1), ring(k, i + 1)});
    }
    s.add_triangle({ring(stacks - 1, i), south, ring(stacks - 1, i + 1)});
  }
  return s;
}

MeshSoup soup_of(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles) {
  MeshSoup s;
  s.positions = positions;
  for (const Tri& t : triangles)
    s.add_triangle(t);
  return s;
}

TEST(Hausdorff, IdenticalSoupsAreAtZero) {
  const MeshSoup grid = testing::grid_soup(3, 2);
  EXPECT_EQ(hausdorff_distance(grid, grid), 0.0);
  const MeshSoup sphere = uv_sphere(12, 24);
  EXPECT_LT(hausdorff_distance(sphere, sphere), 1e-12);
}

TEST(Hausdorff, SquareShiftedAlongItsNormal) {
  const MeshSoup square = testing::grid_soup(1, 1);
  const MeshSoup shifted = transformed(square, 1.0, {0, 0, 0.1});
  EXPECT_NEAR(hausdorff_distance(square, shifted), 0.1, 1e-9);
  EXPECT_NEAR(one_sided_hausdorff(square, shifted), 0.1, 1e-9);
  EXPECT_NEAR(one_sided_hausdorff(shifted, square), 0.1, 1e-9);
}

TEST(Hausdorff, HalfSquareIsInsideTheFullOne) {
  // The unit square as a 2 × 2 grid of half-metre cells; its left half is the group "wall".
  const MeshSoup full = transformed(testing::grid_soup(2, 2, false, true), 0.5, {0, 0, 0});
  const MeshSoup half = extract_group(full, "wall");
  ASSERT_EQ(half.face_count(), 4u);
  EXPECT_NEAR(one_sided_hausdorff(half, full), 0.0, 1e-12);
  // The far edge x = 1 is 0.5 from the half; its corners and midpoint are vertices, so the
  // sampled value is the true one at any spacing (the bound would allow spacing/√3 less).
  for (const double spacing : {0.02, 0.3, 10.0}) {
    EXPECT_NEAR(one_sided_hausdorff(full, half, {spacing}), 0.5, 1e-12) << spacing;
    EXPECT_NEAR(hausdorff_distance(full, half, {spacing}), 0.5, 1e-12) << spacing;
  }
}

TEST(Hausdorff, SphereAndAScaledCopy) {
  const MeshSoup sphere = uv_sphere(12, 24);
  const MeshSoup larger = transformed(sphere, 1.1, {0, 0, 0});
  // Each vertex of the larger one is 0.1 from its unscaled self, its nearest point on the
  // smaller convex hull; no point of either is farther than 0.1 from the other.
  EXPECT_NEAR(one_sided_hausdorff(larger, sphere), 0.1, 1e-9);
  EXPECT_NEAR(hausdorff_distance(sphere, larger), 0.1, 1e-9);
  const double inward = one_sided_hausdorff(sphere, larger);
  EXPECT_GT(inward, 0.05);
  EXPECT_LE(inward, 0.1 + 1e-12);
}

TEST(Hausdorff, InteriorMaximumIsWithinTheSamplingBound) {
  // An equilateral triangle against its own three corners (point-like faces): the farthest
  // point is the centre, at the circumradius 1/√3, which no grid hits exactly.
  const std::vector<Vec3> corners{{0, 0, 0}, {1, 0, 0}, {0.5, std::sqrt(3.0) / 2, 0}};
  const MeshSoup triangle = soup_of(corners, {{0, 1, 2}});
  const MeshSoup points = soup_of(corners, {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}});
  const double radius = 1 / std::sqrt(3.0);
  for (const double spacing : {0.02, 0.1, 0.3}) {
    const double h = one_sided_hausdorff(triangle, points, {spacing});
    EXPECT_LE(h, radius + 1e-12) << spacing;
    EXPECT_GE(h, radius - spacing / std::sqrt(3.0)) << spacing;
  }
  EXPECT_NEAR(one_sided_hausdorff(points, triangle), 0.0, 1e-12);
  // No grid: vertices and edge midpoints, the latter 0.5 from the nearest corner.
  EXPECT_NEAR(one_sided_hausdorff(triangle, points, {0.0}), 0.5, 1e-12);
}

TEST(Hausdorff, DegenerateFacesAreTheirSegmentsAndPoints) {
  // Collinear, with the longest side between the 2nd and 3rd corners: CGAL 5.5's own
  // projection would measure the corner (-2,0,0) as 1 away from its face.
  const MeshSoup line = soup_of({{-1, 0, 0}, {0, 0, 0}, {-2, 0, 0}}, {{0, 1, 2}});
  EXPECT_NEAR(hausdorff_distance(line, line), 0.0, 1e-12);
  const MeshSoup above = transformed(line, 1.0, {0, 0, 0.25});
  EXPECT_NEAR(hausdorff_distance(line, above), 0.25, 1e-12);
  // Repeated corners, a point face and a face with a non-finite corner next to a square.
  MeshSoup mixed = testing::grid_soup(1, 1);
  mixed.positions.push_back({0.5, 0.5, 0.0});
  mixed.positions.push_back({0, 0, std::numeric_limits<double>::quiet_NaN()});
  mixed.add_triangle({0, 0, 3});
  mixed.add_triangle({4, 4, 4});
  mixed.add_triangle({0, 1, 5});
  EXPECT_NEAR(hausdorff_distance(mixed, testing::grid_soup(1, 1)), 0.0, 1e-12);
  const MeshSoup only_infinite = soup_of({{0, 0, 0}, {1, 0, 0}, {0, kInf, 0}}, {{0, 1, 2}});
  EXPECT_EQ(hausdorff_distance(only_infinite, mixed), kInf);
}

// A flat 10 m triangle against a tent over it whose ridge rises 1 m: the flat one's
// corners lie on the tent, its middle does not. Sampled at its vertices only, as a dense
// mesh is against its simplification, it is at 0; a face longer than the threshold is
// still sampled whole.
TEST(Hausdorff, SmallFacesCanBeSampledAtTheirVerticesOnly) {
  const MeshSoup flat = soup_of({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}}, {{0, 1, 2}});
  const MeshSoup tent = soup_of({{0, 0, 0}, {10, 0, 0}, {0, 10, 0}, {10.0 / 3, 10.0 / 3, 1}},
                                {{0, 1, 3}, {1, 2, 3}, {2, 0, 3}});
  HausdorffOptions vertices;
  vertices.vertices_only_below = 20;  // longer than any edge
  EXPECT_EQ(one_sided_hausdorff(flat, tent, vertices), 0.0);
  HausdorffOptions sampled;
  sampled.sample_spacing = 0.25;
  const double whole = one_sided_hausdorff(flat, tent, sampled);
  EXPECT_GT(whole, 0.5);
  sampled.vertices_only_below = 5;  // the face is longer: sampled as before
  EXPECT_EQ(one_sided_hausdorff(flat, tent, sampled), whole);
}

TEST(Hausdorff, EmptyIsInfinitelyFar) {
  const MeshSoup square = testing::grid_soup(1, 1);
  MeshSoup no_faces;
  no_faces.positions = square.positions;
  EXPECT_EQ(hausdorff_distance(MeshSoup{}, square), kInf);
  EXPECT_EQ(hausdorff_distance(square, no_faces), kInf);
  EXPECT_EQ(hausdorff_distance(MeshSoup{}, MeshSoup{}), kInf);
  EXPECT_EQ(one_sided_hausdorff(square, MeshSoup{}), kInf);
  EXPECT_EQ(one_sided_hausdorff(MeshSoup{}, square), kInf);
}

TEST(Hausdorff, ExtractGroupRenumbersCompactly) {
  // 4 × 2 cells: the left two columns are "wall", the right two "window_0001".
  const MeshSoup soup = testing::grid_soup(4, 2, true, true);
  for (const char* name : {"wall", "window_0001"}) {
    const MeshSoup part = extract_group(soup, name);
    EXPECT_EQ(check_invariants(part), "") << name;
    EXPECT_EQ(part.face_count(), 8u) << name;
    EXPECT_EQ(part.vertex_count(), 9u) << name;  // 3 × 3 grid points
    EXPECT_EQ(part.texcoords.size(), 9u) << name;
    ASSERT_EQ(part.groups.size(), 1u);
    EXPECT_EQ(part.groups[0].name, name);
    EXPECT_EQ(part.materials, soup.materials);
    std::vector<int> uses(part.vertex_count(), 0);
    size_t f = 0;
    for (size_t g = 0; g < soup.face_count(); ++g) {
      if (soup.groups[soup.face_group[g]].name != name) continue;
      ASSERT_LT(f, part.face_count());
      EXPECT_EQ(part.face_group[f], 0);
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(part.positions[part.triangles[f][k]], soup.positions[soup.triangles[g][k]]);
        EXPECT_EQ(part.texcoords[part.triangle_texcoords[f][k]],
                  soup.texcoords[soup.triangle_texcoords[g][k]]);
        ++uses[part.triangles[f][k]];
      }
      ++f;
    }
    EXPECT_EQ(f, part.face_count());
    for (const int u : uses)
      EXPECT_GT(u, 0) << name;
  }
  const MeshSoup none = extract_group(soup, "door_0001");
  EXPECT_EQ(none.face_count(), 0u);
  EXPECT_TRUE(none.groups.empty());
  EXPECT_EQ(hausdorff_distance(none, soup), kInf);
}

}  // namespace
}  // namespace semanticmesh::fusion
