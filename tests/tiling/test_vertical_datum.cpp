// Heights above a geoid reach the globe as PROJ takes them there, checked against PROJ's
// own transformation of the same points and against the geoid grid read here, by hand,
// from the file Debian's proj-data ships (an interpolation of our own, not PROJ's).

#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <vector>

#include "gtx_grid.hpp"
#include "semanticmesh/tiling/enu_anchor.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/vertical_datum.hpp"
#include "test_support.hpp"

namespace semanticmesh::tiling {
namespace {

namespace fs = std::filesystem;
using testing::has_error;

using testing::GtxGrid;
using testing::kEgm96Grid;

// PROJ's own transformation of a point, from `from` to ECEF (EPSG:4978).
Vec3 proj_ecef(const char* from, Vec3 p) {
  OGRSpatialReference source, target;
  source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  EXPECT_EQ(source.SetFromUserInput(from), OGRERR_NONE);
  target.importFromEPSG(4978);
  std::unique_ptr<OGRCoordinateTransformation> t(
      OGRCreateCoordinateTransformation(&source, &target));
  EXPECT_TRUE(t && t->Transform(1, &p[0], &p[1], &p[2]));
  return p;
}

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

// Points of UTM zone 50N (around the synthetic district) and of zone 31N (France).
struct Place {
  const char* crs;
  Vec3 point;
};
const Place kPlaces[] = {
    {"EPSG:32650", {512000, 3456000, 100}},
    {"EPSG:32650", {400123.5, 3300456.25, 12.5}},
    {"EPSG:32631", {446000, 5405000, 80}},  // near Sceaux
    {"EPSG:32631", {700000, 4800000, 0}},
};

TEST(VerticalDatum, EgmHeightsReachEcefAsProjTakesThem) {
  REQUIRE_EGM96_GRID();
  for (const Place& place : kPlaces) {
    SCOPED_TRACE(place.crs);
    const Result<Crs> crs = with_geoid(*parse_crs(place.crs), "egm96");
    ASSERT_TRUE(crs.ok());
    EXPECT_EQ(to_string(*crs), std::string(place.crs) + "+5773");
    Result<FrameToGlobe> globe = FrameToGlobe::create({*crs, {0, 0, 0}});
    ASSERT_TRUE(globe.ok());
    const Result<Vec3> ours = globe->to_ecef(place.point);
    ASSERT_TRUE(ours.ok());
    const std::string compound = std::string(place.crs) + "+5773";
    EXPECT_LT(distance(*ours, proj_ecef(compound.c_str(), place.point)), 0.01);
  }
}

TEST(VerticalDatum, EgmHeightsAreTheEllipsoidalOnesLessTheGeoidsUndulation) {
  REQUIRE_EGM96_GRID();
  const GtxGrid grid(kEgm96Grid);
  for (const Place& place : kPlaces) {
    SCOPED_TRACE(place.crs);
    Result<FrameToGlobe> plain = FrameToGlobe::create({*parse_crs(place.crs), {0, 0, 0}});
    Result<FrameToGlobe> geoid =
        FrameToGlobe::create({*with_geoid(*parse_crs(place.crs), "egm96"), {0, 0, 0}});
    ASSERT_TRUE(plain.ok() && geoid.ok());
    const Geodetic e = *plain->to_geodetic(place.point);
    const Geodetic g = *geoid->to_geodetic(place.point);
    EXPECT_NEAR(g.lat, e.lat, 1e-9);
    EXPECT_NEAR(g.lon, e.lon, 1e-9);
    EXPECT_NEAR(e.height, place.point[2], 1e-6);  // no datum: taken as ellipsoidal
    const double undulation = grid.at(e.lat, e.lon);
    EXPECT_GT(std::abs(undulation), 1.0);  // the test means something there
    EXPECT_NEAR(g.height - place.point[2], undulation, 0.01);
  }
}

TEST(VerticalDatum, AGridFileGivesTheHeightsItsGeoidNames) {
  REQUIRE_EGM96_GRID();
  const Result<Crs> named = with_geoid(*parse_crs("EPSG:32650"), "egm96");
  const Result<Crs> file = with_geoid(*parse_crs("EPSG:32650"), kEgm96Grid.string());
  ASSERT_TRUE(named.ok() && file.ok());
  EXPECT_EQ(file->kind, Crs::Kind::Wkt);
  EXPECT_NE(file->wkt.find("egm96_15.gtx"), std::string::npos);
  EXPECT_TRUE(has_vertical_datum(*file));
  Result<FrameToGlobe> a = FrameToGlobe::create({*named, {512000, 3456000, 0}});
  Result<FrameToGlobe> b = FrameToGlobe::create({*file, {512000, 3456000, 0}});
  ASSERT_TRUE(a.ok() && b.ok());
  for (const Vec3& p : {Vec3{0, 0, 50}, Vec3{-800, 1200, 3}}) {
    EXPECT_LT(distance(*a->to_ecef(p), *b->to_ecef(p)), 0.001);
  }
  // The anchor of a tile: its ENU frame sits at the ellipsoidal height.
  const Result<EnuAnchor> anchor = enu_anchor(*a, {0, 0, 50});
  ASSERT_TRUE(anchor.ok());
  EXPECT_NEAR(anchor->geodetic.height - 50,
              GtxGrid(kEgm96Grid).at(anchor->geodetic.lat, anchor->geodetic.lon), 0.01);
}

TEST(VerticalDatum, ACompoundCrsSaysItsHeightsAndTakesNoGeoid) {
  EXPECT_TRUE(has_vertical_datum(*parse_crs("EPSG:7415")));  // RD New + NAP height
  EXPECT_TRUE(has_vertical_datum(*parse_crs("EPSG:32650+5773")));
  EXPECT_FALSE(has_vertical_datum(*parse_crs("EPSG:32650")));
  EXPECT_FALSE(has_vertical_datum(*parse_crs("ENU:48.77,2.29")));
  EXPECT_TRUE(has_error(with_geoid(*parse_crs("EPSG:7415"), "egm96").diagnostics, "", 0,
                        "already says what its heights are above (it is compound): drop --geoid"));
}

// NAP heights need the Dutch geoid grid (nlgeo2018), which Debian's proj-data does not
// hold: without it PROJ's fallback would keep NAP heights as ellipsoidal ones, some 43 m
// under the ground. That is refused; with the grid installed, the heights do move.
TEST(VerticalDatum, AMissingGeoidGridIsAnErrorNotHeightsKeptAsTheyAre) {
  const Vec3 amersfoort{155000, 463000, 10};
  Result<FrameToGlobe> globe = FrameToGlobe::create({*parse_crs("EPSG:7415"), {0, 0, 0}});
  if (!globe.ok()) {
    EXPECT_TRUE(has_error(globe.diagnostics, "", 0,
                          "needs a geoid grid PROJ does not have (EGM96's is in Debian's "
                          "proj-data; put others in PROJ's data folder"));
    return;
  }
  const Result<Geodetic> g = globe->to_geodetic(amersfoort);
  ASSERT_TRUE(g.ok());
  EXPECT_GT(g->height - amersfoort[2], 30.0);
}

TEST(VerticalDatum, WrongGeoidsAreErrorsThatSayWhatToGive) {
  const Crs utm = *parse_crs("EPSG:32650");
  struct Case {
    Crs crs;
    const char* geoid;
    const char* says;
  };
  const Case cases[] = {
      {*parse_crs("ENU:48.77,2.29"), "egm96", "--geoid does not apply to an ENU frame"},
      {utm, "EPSG:4326",
       "EPSG:4326 is not a vertical CRS PROJ knows (EGM96 heights are "
       "EPSG:5773, EGM2008 EPSG:3855)"},
      {utm, "EPSG:x", "invalid vertical CRS 'EPSG:x': expected egm96, egm2008"},
      {utm, "/no/such/grid.gtx", "no geoid grid file '/no/such/grid.gtx'"},
      {utm, "egm69", "no geoid grid file 'egm69' (name egm96 or egm2008"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.geoid);
    const Result<Crs> r = with_geoid(c.crs, c.geoid);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r.diagnostics, "", 0, c.says));
  }
}

TEST(VerticalDatum, AWktCrsBecomesACompoundWkt) {
  REQUIRE_EGM96_GRID();
  OGRSpatialReference utm;
  utm.importFromEPSG(32650);
  char* wkt = nullptr;
  utm.exportToWkt(&wkt);
  const Result<Crs> crs = with_geoid(*parse_crs(wkt), "egm96");
  CPLFree(wkt);
  ASSERT_TRUE(crs.ok());
  EXPECT_EQ(crs->kind, Crs::Kind::Wkt);
  EXPECT_TRUE(has_vertical_datum(*crs));
  Result<FrameToGlobe> globe = FrameToGlobe::create({*crs, {0, 0, 0}});
  ASSERT_TRUE(globe.ok());
  const Vec3 p{512000, 3456000, 100};
  EXPECT_LT(distance(*globe->to_ecef(p), proj_ecef("EPSG:32650+5773", p)), 0.01);
}

}  // namespace
}  // namespace semanticmesh::tiling
