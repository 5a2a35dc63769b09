// Extents of tiles that could not be scanned, from their names' grid cells.

#include <gtest/gtest.h>

#include "semanticmesh/tiling/tile_grid.hpp"

namespace semanticmesh::tiling {
namespace {

TEST(TileGrid, NamesGiveTheirCell) {
  EXPECT_EQ(tile_cell("Tile_+001_-002"), (std::array<int, 2>{1, -2}));
  EXPECT_EQ(tile_cell("Tile_-010_+000_+003"), (std::array<int, 2>{-10, 0}));
  EXPECT_EQ(tile_cell("Tile_+000_+000"), (std::array<int, 2>{0, 0}));
  EXPECT_FALSE(tile_cell("Tile_x_+000"));
  EXPECT_FALSE(tile_cell("Tile_+001"));
  EXPECT_FALSE(tile_cell("Tile_+001_+002x"));
  EXPECT_FALSE(tile_cell("facade"));
}

// A 3 x 2 grid of 100 m tiles whose scanned extents are a little inside their cells (a
// tile's vertices rarely reach its cell's edge): a missing tile gets its cell back.
TEST(TileGrid, AnUnscannedTileTakesItsCell) {
  std::vector<TileExtent> e;
  std::vector<char> known;
  for (int j = 0; j < 2; ++j) {
    for (int i = 0; i < 3; ++i) {
      const std::string name = "Tile_+00" + std::to_string(i) + "_+00" + std::to_string(j);
      e.push_back({name,
                   {500 + 100.0 * i + 2, 40 + 100.0 * j + 1},
                   {500 + 100.0 * (i + 1) - 1, 40 + 100.0 * (j + 1) - 3}});
      known.push_back(1);
    }
  }
  known[4] = 0;  // Tile_+001_+001
  const std::vector<TileExtent> before = e;
  e[4].lo = e[4].hi = {0, 0};
  const std::vector<TileExtent> out = estimate_unknown_extents(e, known);
  ASSERT_EQ(out.size(), 6u);
  for (size_t k = 0; k < 6; ++k) {
    if (k == 4) continue;
    EXPECT_EQ(out[k].lo, before[k].lo);
    EXPECT_EQ(out[k].hi, before[k].hi);
  }
  // The cell is [600, 700] x [140, 240]; the estimate covers it, within the known tiles'
  // own margins, and is no larger than the largest tile.
  EXPECT_NEAR(out[4].lo[0], 600, 2.5);
  EXPECT_NEAR(out[4].hi[0], 700, 2.5);
  EXPECT_NEAR(out[4].lo[1], 140, 2.5);
  EXPECT_NEAR(out[4].hi[1], 240, 2.5);
  EXPECT_LE(out[4].hi[0] - out[4].lo[0], 100.0);
}

TEST(TileGrid, OneKnownColumnTakesItsTileSizeAsThePitch) {
  std::vector<TileExtent> e = {{"Tile_+000_+000", {0, 0}, {50, 50}},
                               {"Tile_+000_+001", {0, 50}, {50, 100}},
                               {"Tile_+001_+001", {}, {}}};
  const std::vector<TileExtent> out = estimate_unknown_extents(e, {1, 1, 0});
  EXPECT_DOUBLE_EQ(out[2].lo[0], 50);
  EXPECT_DOUBLE_EQ(out[2].hi[0], 100);
  EXPECT_DOUBLE_EQ(out[2].lo[1], 50);
  EXPECT_DOUBLE_EQ(out[2].hi[1], 100);
}

// No cell in the name, or nothing known: the whole set (any building may be on it).
TEST(TileGrid, WithoutACellTheTileMayBeAnywhere) {
  std::vector<TileExtent> e = {{"Tile_+000_+000", {0, 0}, {50, 50}},
                               {"Tile_+003_+000", {150, 0}, {200, 40}},
                               {"odd", {}, {}}};
  std::vector<TileExtent> out = estimate_unknown_extents(e, {1, 1, 0});
  EXPECT_EQ(out[2].lo, (Point2{0, 0}));
  EXPECT_EQ(out[2].hi, (Point2{200, 50}));
  out = estimate_unknown_extents({{"Tile_+000_+000", {}, {}}}, {0});
  EXPECT_LT(out[0].lo[0], -1e300);
  EXPECT_GT(out[0].hi[1], 1e300);
}

}  // namespace
}  // namespace semanticmesh::tiling
