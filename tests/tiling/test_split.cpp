// The splitter on hand-made tiles: a building cut by a tile border, the ground around it
// and a tree touching it.

#include <gtest/gtest.h>

#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/tiling/split.hpp"
#include "test_support.hpp"

namespace semanticmesh::tiling {
namespace {

MeshSoup moved(MeshSoup s, const Vec3& by) {
  for (Vec3& p : s.positions)
    p = {p[0] + by[0], p[1] + by[1], p[2] + by[2]};
  return s;
}

double total_area(const MeshSoup& s) {
  double a = 0;
  for (size_t f = 0; f < s.face_count(); ++f)
    a += triangle_area(s, f);
  return a;
}

// Tile 0 holds x in [0, 20], tile 1 x in [20, 40]. The building is a 12 x 6 roof grid
// at z = 10 over [14, 26] x [2, 8], cut at x = 20 with the seam vertices of tile 1 off
// by 0.2 mm; the ground is a 1 m grid at z = 0 in each tile, with no faces under the
// roof nor on the footprint b2, which thus gets none; a tree (a tetrahedron) stands at the
// building's east wall, partly inside the footprint's tolerance.
MeshSoup ground(double x0) {
  const MeshSoup grid = moved(testing::grid_soup(20, 10), {x0, 0, 0});
  std::vector<char> keep(grid.face_count());
  for (size_t f = 0; f < grid.face_count(); ++f) {
    const Tri& t = grid.triangles[f];
    const double cx =
        (grid.positions[t[0]][0] + grid.positions[t[1]][0] + grid.positions[t[2]][0]) / 3;
    const double cy =
        (grid.positions[t[0]][1] + grid.positions[t[1]][1] + grid.positions[t[2]][1]) / 3;
    keep[f] = !(cx > 14 && cx < 26 && cy > 2 && cy < 8) && !(cx > 2 && cx < 4 && cy > 2 && cy < 4);
  }
  return select_faces(grid, keep);
}

struct Fixture {
  LocalFrame frame{*parse_crs("EPSG:32650"), {512000, 3456000, 0}};
  std::vector<Footprint> footprints;
  std::vector<TileExtent> tiles{{"Tile_0", {0, 0}, {20, 10}}, {"Tile_1", {20, 0}, {40, 10}}};
  MeshSoup tile[2];
  size_t roof_faces = 0;

  Fixture() {
    Footprint b;
    b.id = "b1";
    b.polygons.push_back({{{14, 2}, {26, 2}, {26, 8}, {14, 8}}, {}});
    Footprint empty;
    empty.id = "b2";
    empty.polygons.push_back({{{2, 2}, {4, 2}, {4, 4}, {2, 4}}, {}});
    Footprint outside;
    outside.id = "b3";
    outside.polygons.push_back({{{100, 100}, {104, 100}, {104, 104}, {100, 104}}, {}});
    footprints = {b, empty, outside};
    const MeshSoup left = moved(testing::grid_soup(6, 6), {14, 2, 10});
    MeshSoup right = moved(testing::grid_soup(6, 6), {20, 2, 10});
    for (Vec3& p : right.positions) {
      if (p[0] == 20) p[0] += 2e-4;
    }
    roof_faces = left.face_count() + right.face_count();
    tile[0] = ground(0);
    append_soup(tile[0], left);
    tile[1] = ground(20);
    append_soup(tile[1], right);
    MeshSoup tree = testing::tetrahedron_soup();
    for (Vec3& p : tree.positions)
      p = {26.2 + 2 * p[0], 5 + 2 * p[1], 9 + 2 * p[2]};
    append_soup(tile[1], tree);
  }
};

TEST(Split, AssemblesABuildingAcrossATileSeamAndKeepsEveryFace) {
  Fixture fx;
  Splitter splitter(fx.frame, fx.footprints, fx.tiles);
  const std::vector<size_t> order = splitter.visit_order();
  ASSERT_EQ(order.size(), 2u);

  TileOutput first = splitter.add_tile(0, fx.tile[0]);
  EXPECT_TRUE(first.released.empty());  // b1 waits for tile 1
  EXPECT_EQ(splitter.waiting(), 1u);
  EXPECT_EQ(first.account.faces_to_buildings, fx.roof_faces / 2);
  TileOutput second = splitter.add_tile(1, fx.tile[1]);
  ASSERT_EQ(second.released.size(), 1u);
  EXPECT_EQ(splitter.waiting(), 0u);
  EXPECT_EQ(splitter.max_waiting(), 1u);
  EXPECT_TRUE(splitter.finish().empty());
  EXPECT_EQ(splitter.empty_footprints(), (std::vector<std::string>{"b2", "b3"}));

  const SplitBuilding& b = second.released[0];
  EXPECT_EQ(b.id, "b1");
  EXPECT_TRUE(b.complete);
  EXPECT_EQ(b.tiles, (std::vector<std::string>{"Tile_0", "Tile_1"}));
  EXPECT_EQ(b.faces, fx.roof_faces);  // the tree stays out, the ground too
  EXPECT_EQ(b.seam_vertices_welded, 7u);
  EXPECT_EQ(b.faces_collapsed, 0u);
  EXPECT_NEAR(b.area, 72.0, 1e-9);
  // Welded: one roof with one border loop, in its own frame at the footprint's centroid.
  EXPECT_EQ(b.mesh.vertex_count(), 13u * 7u);
  EXPECT_EQ(analyze_topology(b.mesh).border_loops, 1u);
  ASSERT_TRUE(b.mesh.frame.has_value());
  EXPECT_EQ(b.mesh.frame->origin, (Vec3{512020, 3456005, 0}));
  const Bounds box = bounds(b.mesh);
  EXPECT_DOUBLE_EQ(box.min[0], -6);
  EXPECT_DOUBLE_EQ(box.max[1], 3);

  // Nothing lost: per tile, buildings + remainder = input, faces and area.
  for (const TileOutput* t : {&first, &second}) {
    EXPECT_EQ(t->account.faces_to_buildings + t->account.faces_to_remainder, t->account.faces_in);
    EXPECT_EQ(t->remainder.face_count(), t->account.faces_to_remainder);
    EXPECT_NEAR(t->account.area_to_buildings + t->account.area_to_remainder, t->account.area_in,
                1e-9 * t->account.area_in);
    EXPECT_NEAR(total_area(t->remainder), t->account.area_to_remainder, 1e-9);
  }
  EXPECT_EQ(second.account.faces_to_remainder, 400u - 72u + 4u);  // ground and tree
  EXPECT_EQ(second.account.pieces, 3u);
}

TEST(Split, AContinuousSkinIsSplitFaceByFace) {
  // Ground and roof as one connected piece: a 40 x 10 grid, the footprint over part of it.
  Footprint b;
  b.id = "b1";
  b.polygons.push_back({{{10, 2}, {20, 2}, {20, 8}, {10, 8}}, {}});
  Splitter splitter(LocalFrame{}, {b}, {{"t", {0, 0}, {40, 10}}});
  TileOutput out = splitter.add_tile(0, testing::grid_soup(40, 10));
  EXPECT_EQ(out.account.pieces_split, 1u);
  ASSERT_EQ(out.released.size(), 1u);
  // Faces whose centroid is within 0.5 m of [10, 20] x [2, 8]: lower triangles of cell
  // (i, j) have their centroid at (i + 2/3, j + 1/3), so i = 9..19, j = 2..8; upper ones
  // at (i + 1/3, j + 2/3), so i = 10..20, j = 1..7: 77 each.
  const size_t faces = out.released[0].faces;
  EXPECT_EQ(faces + out.account.faces_to_remainder, 800u);
  EXPECT_EQ(faces, 154u);
}

TEST(Split, VisitOrderFollowsNeighbours) {
  // A 4 x 4 grid of tiles given in a scrambled order: consecutive tiles in the visit order
  // are always neighbours (a Hilbert curve never jumps).
  std::vector<TileExtent> tiles;
  for (int k = 0; k < 16; ++k) {
    const int i = (k * 7) % 16;
    const double x = (i % 4) * 100.0, y = (i / 4) * 100.0;
    std::string name = "t";
    name += std::to_string(i);
    tiles.push_back({name, {x, y}, {x + 100, y + 100}});
  }
  Splitter splitter(LocalFrame{}, {}, tiles);
  const std::vector<size_t> order = splitter.visit_order();
  ASSERT_EQ(order.size(), 16u);
  for (size_t k = 1; k < order.size(); ++k) {
    const TileExtent &a = tiles[order[k - 1]], &b = tiles[order[k]];
    EXPECT_DOUBLE_EQ(std::abs(a.lo[0] - b.lo[0]) + std::abs(a.lo[1] - b.lo[1]), 100.0);
  }
}

}  // namespace
}  // namespace semanticmesh::tiling
