#include <gtest/gtest.h>

#include <cmath>

#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/utm_zone.hpp"
#include "test_support.hpp"

namespace semanticmesh::tiling {
namespace {

LocalFrame frame(const char* srs, Vec3 origin = {0, 0, 0}) {
  return {*parse_crs(srs), origin};
}

TEST(Geodesy, EcefOfKnownPoints) {
  const Vec3 equator = geodetic_to_ecef({0, 0, 0});
  EXPECT_NEAR(equator[0], 6378137.0, 1e-6);  // WGS84 semi-major axis
  EXPECT_NEAR(equator[1], 0.0, 1e-6);
  const Vec3 pole = geodetic_to_ecef({90, 0, 0});
  EXPECT_NEAR(pole[2], 6356752.314245, 1e-5);  // semi-minor axis
  const Geodetic back = ecef_to_geodetic(geodetic_to_ecef({48.7767, 2.2994, 120.5}));
  EXPECT_NEAR(back.lat, 48.7767, 1e-12);
  EXPECT_NEAR(back.lon, 2.2994, 1e-12);
  EXPECT_NEAR(back.height, 120.5, 1e-6);
}

TEST(Geodesy, UtmCentralMeridianOnTheEquator) {
  // UTM zone 50N: central meridian 117°E, false easting 500 km.
  Result<FrameToGlobe> t = FrameToGlobe::create(frame("EPSG:32650", {500000, 0, 0}));
  ASSERT_TRUE(t.ok());
  Result<Geodetic> g = t->to_geodetic({0, 0, 35});
  ASSERT_TRUE(g.ok());
  EXPECT_NEAR(g->lat, 0.0, 1e-9);
  EXPECT_NEAR(g->lon, 117.0, 1e-9);
  EXPECT_DOUBLE_EQ(g->height, 35.0);
  // 1 km north of it along the meridian: scale factor 0.9996 on the central meridian.
  Result<Geodetic> north = t->to_geodetic({0, 999.6, 0});
  ASSERT_TRUE(north.ok());
  EXPECT_NEAR(north->lon, 117.0, 1e-9);
  EXPECT_NEAR(north->lat, 1000.0 / 110574.27, 1e-7);  // meridian arc: 110574.27 m/degree there
}

TEST(Geodesy, GeographicCrsUsesGisAxisOrder) {
  Result<FrameToGlobe> t = FrameToGlobe::create(frame("EPSG:4326"));
  ASSERT_TRUE(t.ok());
  Result<Geodetic> g = t->to_geodetic({2.2994, 48.7767, 10});  // x = longitude
  ASSERT_TRUE(g.ok());
  EXPECT_NEAR(g->lon, 2.2994, 1e-12);
  EXPECT_NEAR(g->lat, 48.7767, 1e-12);
}

TEST(Geodesy, EnuFrameIsTheTangentPlane) {
  Result<FrameToGlobe> t = FrameToGlobe::create(frame("ENU:48.7767,2.2994", {0, 0, 100}));
  ASSERT_TRUE(t.ok());
  Result<Geodetic> g = t->to_geodetic({0, 0, 0});
  ASSERT_TRUE(g.ok());
  EXPECT_NEAR(g->lat, 48.7767, 1e-12);
  EXPECT_NEAR(g->lon, 2.2994, 1e-12);
  EXPECT_NEAR(g->height, 100.0, 1e-6);
  Result<Vec3> up = t->to_ecef({0, 0, 1});
  Result<Vec3> base = t->to_ecef({0, 0, 0});
  ASSERT_TRUE(up.ok() && base.ok());
  const double d = std::hypot((*up)[0] - (*base)[0], (*up)[1] - (*base)[1], (*up)[2] - (*base)[2]);
  EXPECT_NEAR(d, 1.0, 1e-8);  // ECEF doubles near 6.4e6 m: ulp ~1e-9
}

TEST(Geodesy, UnknownCrsIsAnError) {
  Result<FrameToGlobe> t = FrameToGlobe::create(frame("EPSG:999999"));
  ASSERT_FALSE(t.ok());
  EXPECT_NE(t.diagnostics.items()[0].message.find("PROJ does not know"), std::string::npos);
  // A frame, not a file: no file or line (the reader of the frame's file names them).
  EXPECT_TRUE(testing::has_error(t.diagnostics, "", 0, "PROJ does not know the CRS 'EPSG:999999'"));
}

}  // namespace
}  // namespace semanticmesh::tiling

namespace semanticmesh::tiling {
namespace {

// The zones a GIS would pick, exceptions and poles included.
TEST(UtmZone, StandardZonesWithTheirExceptions) {
  EXPECT_EQ(utm_zone_crs({31.2, 117.0, 0}).epsg, 32650);  // the synthetic district's
  EXPECT_EQ(utm_zone_crs({48.78, 2.29, 0}).epsg, 32631);  // Sceaux
  EXPECT_EQ(utm_zone_crs({-33.9, 18.4, 0}).epsg, 32734);  // Cape Town: south
  EXPECT_EQ(utm_zone_crs({60.4, 5.3, 0}).epsg, 32632);    // Bergen: 32V, not 31
  EXPECT_EQ(utm_zone_crs({78.2, 15.6, 0}).epsg, 32633);   // Longyearbyen: 33X
  EXPECT_EQ(utm_zone_crs({85.0, 10.0, 0}).epsg, 32661);   // UPS north
  EXPECT_EQ(utm_zone_crs({-85.0, 10.0, 0}).epsg, 32761);  // UPS south
  EXPECT_EQ(utm_zone_crs({0.0, -180.0, 0}).epsg, 32601);
  EXPECT_EQ(utm_zone_crs({0.0, 179.99, 0}).epsg, 32660);
}

// ECEF (EPSG:4978) to a projected CRS exactly: what 3D Tiles input goes through.
TEST(UtmZone, EcefReachesTheZoneThroughCrsTransform) {
  const Geodetic g{31.2, 117.1, 35.0};
  Result<CrsTransform> t = CrsTransform::create(*parse_crs("EPSG:4978"), utm_zone_crs(g));
  ASSERT_TRUE(t.ok());
  Result<Vec3> p = t->apply(geodetic_to_ecef(g));
  ASSERT_TRUE(p.ok());
  Result<CrsTransform> back =
      CrsTransform::create(*parse_crs("EPSG:32650"), *parse_crs("EPSG:4326"));
  Result<Vec3> ll = back->apply(*p);
  ASSERT_TRUE(ll.ok());
  EXPECT_NEAR((*ll)[0], g.lon, 1e-9);
  EXPECT_NEAR((*ll)[1], g.lat, 1e-9);
  EXPECT_NEAR((*p)[2], 35.0, 1e-6);  // ellipsoidal height passes through
}

// The batched transform gives what one point at a time gives, ENU ends included.
TEST(UtmZone, ApplyAllMatchesApplyPointByPoint) {
  for (const char* from : {"EPSG:4978", "ENU:31.2,117.1", "EPSG:32650"}) {
    Result<CrsTransform> t = CrsTransform::create(*parse_crs(from), *parse_crs("ENU:31.2,117.2"));
    ASSERT_TRUE(t.ok()) << from;
    std::vector<Vec3> points;
    for (int i = 0; i < 5000; ++i) {  // more than one batch
      const Geodetic g{31.2 + i * 1e-5, 117.1 + i * 2e-5, 10.0 + i % 7};
      points.push_back(std::string_view(from) == "EPSG:4978" ? geodetic_to_ecef(g)
                                                             : Vec3{100.0 + i, 50.0 - i, 1.0 * i});
    }
    if (std::string_view(from) == "EPSG:32650") {
      for (Vec3& p : points)
        p = {512000 + p[0], 3456000 + p[1], p[2]};
    }
    std::vector<Vec3> all = points;
    ASSERT_TRUE(t->apply_all(all).empty()) << from;
    for (size_t i = 0; i < points.size(); i += 499) {
      Result<Vec3> one = t->apply(points[i]);
      ASSERT_TRUE(one.ok());
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(all[i][k], (*one)[k]) << from << " point " << i;
    }
  }
}

}  // namespace
}  // namespace semanticmesh::tiling
