// Footprints in a tile set's frame and the point -> footprint lookup the splitter uses.

#include <gtest/gtest.h>

#include <GeographicLib/LocalCartesian.hpp>

#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "test_support.hpp"

namespace semanticmesh::tiling {
namespace {

Footprint square(const std::string& id, double x0, double y0, double size) {
  Footprint f;
  f.id = id;
  f.polygons.push_back({{{x0, y0}, {x0 + size, y0}, {x0 + size, y0 + size}, {x0, y0 + size}}, {}});
  return f;
}

TEST(FootprintIndex, SignedDistanceIsPositiveInsideAndNegativeInCourtyards) {
  Footprint f = square("a", 0, 0, 10);
  f.polygons[0].holes.push_back({{4, 4}, {4, 6}, {6, 6}, {6, 4}});  // clockwise courtyard
  EXPECT_DOUBLE_EQ(signed_distance(f.polygons[0], {1, 5}), 1.0);
  EXPECT_DOUBLE_EQ(signed_distance(f.polygons[0], {-2, 5}), -2.0);
  EXPECT_DOUBLE_EQ(signed_distance(f.polygons[0], {5, 5}), -1.0);  // in the courtyard
  EXPECT_DOUBLE_EQ(signed_distance(f.polygons[0], {3, 5}), 1.0);   // between wall and yard
}

TEST(FootprintIndex, OwnerTakesTheDeepestFootprintWithinTolerance) {
  const std::vector<Footprint> fps = {square("a", 0, 0, 10), square("b", 10, 0, 10),
                                      square("c", 100, 100, 5)};
  const FootprintIndex index(fps);
  EXPECT_EQ(index.owner({5, 5}, 0.5), 0);
  EXPECT_EQ(index.owner({10.2, 5}, 0.5), 1);  // just inside b, within a's tolerance
  EXPECT_EQ(index.owner({9.9, 5}, 0.5), 0);
  EXPECT_EQ(index.owner({10, 5}, 0.5), 0);    // on the shared wall: the lower index
  EXPECT_EQ(index.owner({-0.4, 5}, 0.5), 0);  // outside, within tolerance
  EXPECT_EQ(index.owner({-0.6, 5}, 0.5), kNone);
  EXPECT_EQ(index.owner({50, 50}, 0.5), kNone);
  EXPECT_EQ(index.owner({102, 102}, 0.0), 2);
  EXPECT_EQ(index.overlapping({9, 1}, {11, 2}, 0.0), (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(index.overlapping({20.4, 1}, {30, 2}, 0.5), (std::vector<int32_t>{1}));
  EXPECT_TRUE(index.overlapping({30, 30}, {40, 40}, 1.0).empty());
}

TEST(FootprintIndex, FootprintsAreBroughtIntoTheTileFrame) {
  LocalFrame utm{*parse_crs("EPSG:32650"), {512000, 3456000, 0}};
  FootprintSet in_utm;
  in_utm.crs = utm.crs;
  in_utm.footprints = {square("a", 512010, 3456020, 30)};
  Result<FootprintSet> same = footprints_in_frame(in_utm, utm);
  ASSERT_TRUE(same.ok());
  EXPECT_EQ(same->footprints[0].polygons[0].outer[0], (Point2{10, 20}));  // origin subtracted

  // The same footprint given in EPSG:4326 lands within a millimetre of it.
  Result<CrsTransform> to_wgs84 = CrsTransform::create(utm.crs, *parse_crs("EPSG:4326"));
  ASSERT_TRUE(to_wgs84.ok());
  FootprintSet in_wgs84 = in_utm;
  in_wgs84.crs = *parse_crs("EPSG:4326");
  for (Point2& p : in_wgs84.footprints[0].polygons[0].outer) {
    const Vec3 q = *to_wgs84->apply({p[0], p[1], 0});
    p = {q[0], q[1]};
  }
  Result<FootprintSet> back = footprints_in_frame(in_wgs84, utm);
  ASSERT_TRUE(back.ok());
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(back->footprints[0].polygons[0].outer[k][0],
                same->footprints[0].polygons[0].outer[k][0], 1e-3);
    EXPECT_NEAR(back->footprints[0].polygons[0].outer[k][1],
                same->footprints[0].polygons[0].outer[k][1], 1e-3);
  }

  // Into an ENU frame: GeographicLib's tangent plane at the frame's point.
  LocalFrame enu{*parse_crs("ENU:48.7767,2.2994"), {5, -3, 0}};
  FootprintSet geo;
  geo.crs = *parse_crs("EPSG:4326");
  geo.footprints = {square("s", 2.2994, 48.7767, 0.0001)};
  Result<FootprintSet> local = footprints_in_frame(geo, enu);
  ASSERT_TRUE(local.ok());
  const GeographicLib::LocalCartesian plane(48.7767, 2.2994, 0);
  double x = 0, y = 0, z = 0;
  plane.Forward(48.7767 + 0.0001, 2.2994 + 0.0001, 0, x, y, z);
  const Point2 corner = local->footprints[0].polygons[0].outer[2];
  EXPECT_NEAR(corner[0], x - 5, 1e-6);
  EXPECT_NEAR(corner[1], y + 3, 1e-6);
  EXPECT_NEAR(local->footprints[0].polygons[0].outer[0][0], -5, 1e-6);

  // No CRS: taken as the frame's, with a warning.
  FootprintSet bare = in_utm;
  bare.crs.reset();
  Result<FootprintSet> assumed = footprints_in_frame(bare, utm);
  ASSERT_TRUE(assumed.ok());
  EXPECT_EQ(assumed.diagnostics.warning_count(), 1u);
  EXPECT_TRUE(testing::has_warning(assumed.diagnostics, "", 0,
                                   "the footprints carry no CRS: taken to be in the tile set's "
                                   "(EPSG:32650)"));
  EXPECT_EQ(assumed->footprints[0].polygons[0].outer[0], (Point2{10, 20}));
}

}  // namespace
}  // namespace semanticmesh::tiling
