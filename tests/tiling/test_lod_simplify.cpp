// Levels of detail: meshoptimizer's collapses within a bound, seams and borders kept.

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/tiling/lod_simplify.hpp"

namespace semanticmesh::tiling {
namespace {

// A 60 m x 60 m gently wavy surface of 1 m cells (7,200 faces): x < x_split is a wall
// of material 0, the rest a window of material 1, texture coordinates continuous. With
// `apart`, the right part has its own vertices along x = x_split, shifted by `shift`.
MeshSoup wavy(bool apart = false, double shift = 0.0) {
  constexpr int n = 60, x_split = 30;
  MeshSoup s;
  s.materials.resize(2);
  s.materials[0].name = "facade";
  s.materials[1].name = "glass";
  const int32_t wall = s.group_index("wall");
  const int32_t window = s.group_index("window_0001");
  s.groups[window].semantic = SemanticClass::Window;
  auto height = [](double x, double y) { return 0.004 * std::sin(x * 1.3) * std::cos(y * 0.7); };
  auto add_grid = [&](int x0, int x1, double dx) {
    const int32_t base = static_cast<int32_t>(s.positions.size());
    const int w = x1 - x0 + 1;
    for (int j = 0; j <= n; ++j) {
      for (int i = x0; i <= x1; ++i) {
        const double x = i + dx;
        s.positions.push_back({x, double(j), height(x, j)});
        s.texcoords.push_back({x / n, double(j) / n});
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < w - 1; ++i) {
        const int32_t a = base + j * w + i, b = a + 1, c = a + w, d = c + 1;
        const bool left = x0 + i < x_split;
        s.add_triangle({a, b, d}, left ? 0 : 1, left ? wall : window, {a, b, d});
        s.add_triangle({a, d, c}, left ? 0 : 1, left ? wall : window, {a, d, c});
      }
    }
  };
  if (apart) {
    add_grid(0, x_split, 0.0);
    add_grid(x_split, n, shift);
  } else {
    add_grid(0, n, 0.0);
  }
  return s;
}

double group_area(const MeshSoup& s, int32_t group) {
  double a = 0;
  for (size_t f = 0; f < s.face_count(); ++f) {
    if (s.face_group[f] == group) a += triangle_area(s, f);
  }
  return a;
}

size_t positions_on_line(const MeshSoup& s, double x) {
  size_t count = 0;
  for (const Vec3& p : s.positions)
    count += std::abs(p[0] - x) < 1e-3;
  return count;
}

TEST(SimplifySoup, CollapsesWithinTheBoundAndKeepsBordersAndSeams) {
  const MeshSoup soup = wavy();
  SimplifyOptions o;
  o.max_error = 0.05;
  const SimplifiedSoup s = simplify_soup(soup, o);
  ASSERT_EQ(check_invariants(s.soup), "");
  EXPECT_LT(s.soup.face_count(), soup.face_count() / 5);
  EXPECT_GT(s.soup.face_count(), 0u);
  EXPECT_LE(s.estimated_error, o.max_error);
  EXPECT_LT(fusion::hausdorff_distance(s.soup, soup, {0.25}), 2 * o.max_error);
  // The open border kept whole: every one of its 240 positions is still there.
  std::set<Vec3> kept(s.soup.positions.begin(), s.soup.positions.end());
  size_t border = 0;
  for (const Vec3& p : soup.positions) {
    const bool on_border = p[0] == 0 || p[0] == 60 || p[1] == 0 || p[1] == 60;
    if (on_border) border += kept.count(p);
  }
  EXPECT_EQ(border, 240u);
  // Wall and window do not blend: each keeps its area, its material and its texture.
  EXPECT_NEAR(group_area(s.soup, 0), 30 * 60, 1.0);
  EXPECT_NEAR(group_area(s.soup, 1), 30 * 60, 1.0);
  for (size_t f = 0; f < s.soup.face_count(); ++f) {
    EXPECT_EQ(s.soup.face_material[f], s.soup.face_group[f]);
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = s.soup.positions[s.soup.triangles[f][k]];
      const Vec2& uv = s.soup.texcoords[s.soup.triangle_texcoords[f][k]];
      EXPECT_NEAR(uv[0], p[0] / 60, 1e-9);
      EXPECT_NEAR(uv[1], p[1] / 60, 1e-9);
    }
  }
}

TEST(SimplifySoup, PartsWrittenApartAreWeldedSoTheirCommonBorderIsNone) {
  SimplifyOptions o;
  o.max_error = 0.05;
  // The line where the parts meet: a border of each when they stay apart, all locked.
  SimplifyOptions apart = o;
  apart.weld_distance = 0;
  const SimplifiedSoup unwelded = simplify_soup(wavy(true, 2e-5), apart);
  EXPECT_EQ(unwelded.welded_positions, 0u);
  EXPECT_EQ(positions_on_line(unwelded.soup, 30), 2u * 61);
  // Welded (2e-5 m apart, under the millimetre), the line is a seam between materials
  // only, which collapses along itself.
  const SimplifiedSoup welded = simplify_soup(wavy(true, 2e-5), o);
  EXPECT_EQ(welded.welded_positions, 61u);
  EXPECT_LT(positions_on_line(welded.soup, 30), 61u);
  EXPECT_LT(welded.soup.face_count(), unwelded.soup.face_count());
}

TEST(SimplifySoup, AnEmptySoupGivesAnEmptyOne) {
  MeshSoup empty;
  empty.materials.resize(1);
  const SimplifiedSoup s = simplify_soup(empty);
  EXPECT_EQ(s.soup.face_count(), 0u);
  EXPECT_EQ(s.soup.materials.size(), 1u);
}

}  // namespace
}  // namespace semanticmesh::tiling
