#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "io_test_helpers.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using testing::each_is;
using testing::has_error;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

FootprintSet district(bool multi) {
  FootprintSet set;
  set.crs = *parse_crs("EPSG:32650");
  Footprint a;
  a.id = "b1";
  a.height = 0.1 + 0.2;
  a.facade_kind = "curved";
  a.polygons.push_back(
      {{{512345.123456789, 3456789.987654321},
        {512355.1, 3456789.987654321},
        {512355.1, 3456799.3333333335},
        {512345.123456789, 3456799.3333333335}},
       {{{512347.0000000001, 3456791.5}, {512347.0000000001, 3456793.5}, {512349.5, 3456792.5}}}});
  Footprint b;
  b.id = "b2";
  b.polygons.push_back({{{0, 0}, {1e-300, 0}, {1e-300, 1}}, {}});
  if (multi) b.polygons.push_back({{{5, 5}, {6, 5}, {6, 6}, {5, 6}}, {}});
  set.footprints = {a, b};
  return set;
}

void expect_same(const FootprintSet& a, const FootprintSet& b) {
  EXPECT_EQ(a.crs, b.crs);
  ASSERT_EQ(a.footprints.size(), b.footprints.size());
  for (size_t i = 0; i < a.footprints.size(); ++i) {
    const Footprint& x = a.footprints[i];
    const Footprint& y = b.footprints[i];
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.polygons, y.polygons);  // exact doubles
    EXPECT_EQ(std::isnan(x.height), std::isnan(y.height));
    if (!std::isnan(x.height)) {
      EXPECT_EQ(x.height, y.height);
    }
    EXPECT_EQ(x.facade_kind, y.facade_kind);
  }
}

std::string run(const std::string& command) {
  std::string out;
  if (std::FILE* p = popen(command.c_str(), "r")) {
    char buf[4096];
    while (size_t n = std::fread(buf, 1, sizeof buf, p))
      out.append(buf, n);
    pclose(p);
  }
  return out;
}

bool have_ogrinfo() {
  return std::system("command -v ogrinfo >/dev/null 2>&1") == 0;
}

TEST(Footprints, GeoPackageRoundTripIsBitExact) {
  TempDir dir;
  for (const bool multi : {false, true}) {
    const FootprintSet set = district(multi);
    const fs::path file = dir / (multi ? "multi.gpkg" : "single.gpkg");
    const Diagnostics w = write_footprints(file, set);
    ASSERT_TRUE(w.empty()) << format(w.items().at(0));
    EXPECT_FALSE(fs::exists(file.string() + ".part"));
    const Result<FootprintSet> back = read_footprints(file);
    ASSERT_TRUE(back.ok()) << format(back.diagnostics.items().at(0));
    EXPECT_TRUE(back.diagnostics.empty());
    expect_same(set, *back);
    if (have_ogrinfo()) {
      const std::string info = run("ogrinfo -so '" + file.string() + "' 2>&1");
      EXPECT_NE(info.find(multi ? "1: footprints (Multi Polygon)" : "1: footprints (Polygon)"),
                std::string::npos)
          << info;
    }
  }
}

TEST(Footprints, OutputIsDeterministic) {
  TempDir dir;
  ASSERT_TRUE(write_footprints(dir / "a.gpkg", district(true)).empty());
  ASSERT_TRUE(write_footprints(dir / "b.gpkg", district(true)).empty());
  EXPECT_EQ(read_text(dir / "a.gpkg"), read_text(dir / "b.gpkg"));
}

TEST(Footprints, OverwritesAndNamesLayers) {
  TempDir dir;
  ASSERT_TRUE(write_footprints(dir / "f.gpkg", district(true)).empty());
  FootprintSet other = district(false);
  other.footprints.resize(1);
  other.footprints[0].id = "only";
  ASSERT_TRUE(write_footprints(dir / "f.gpkg", other, "buildings").empty());
  FootprintReadOptions options;
  options.layer = "buildings";
  const Result<FootprintSet> back = read_footprints(dir / "f.gpkg", options);
  ASSERT_TRUE(back.ok());
  expect_same(other, *back);

  options.layer = "nope";
  const Result<FootprintSet> missing = read_footprints(dir / "f.gpkg", options);
  ASSERT_FALSE(missing.ok());
  EXPECT_TRUE(each_is(missing.diagnostics, Severity::Error, (dir / "f.gpkg").string(), 0));
  EXPECT_EQ(messages(missing.diagnostics),
            std::vector<std::string>{"no layer 'nope' (layers: buildings)"});
}

TEST(Footprints, ReadsGeoJsonReorientsRingsAndSkipsBadFeatures) {
  TempDir dir;
  write_text(dir / "p.geojson",
             "{\"type\":\"FeatureCollection\",\"features\":[\n"
             // outer ring clockwise, hole counter-clockwise: both the wrong way round
             "{\"type\":\"Feature\",\"properties\":{\"bid\":42,\"height\":12.5,\"facade_kind\":"
             "\"planar\"},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[[[0,0],[0,10],[10,"
             "10],[10,0],[0,0]],[[2,2],[4,2],[4,4],[2,4],[2,2]]]}},\n"
             "{\"type\":\"Feature\",\"properties\":{\"bid\":43},\"geometry\":{\"type\":\"Point\","
             "\"coordinates\":[1,2]}},\n"
             "{\"type\":\"Feature\",\"properties\":{\"bid\":44,\"height\":null},\"geometry\":{"
             "\"type\":\"MultiPolygon\",\"coordinates\":[[[[20,0],[30,0],[30,5],[20,0]]],[[[40,"
             "0],[50,0],[50,5],[40,0]]]]}},\n"
             "{\"type\":\"Feature\",\"properties\":{\"bid\":42},\"geometry\":{\"type\":\"Polygon\","
             "\"coordinates\":[[[0,0],[1,0],[1,1],[0,0]]]}},\n"
             "{\"type\":\"Feature\",\"properties\":{\"bid\":null},\"geometry\":{\"type\":"
             "\"Polygon\",\"coordinates\":[[[0,0],[1,0],[1,1],[0,0]]]}},\n"
             "{\"type\":\"Feature\",\"properties\":{\"bid\":45},\"geometry\":{\"type\":"
             "\"Polygon\",\"coordinates\":[[[0,0],[1,0],[0,0]]]}},\n"
             "{\"type\":\"Feature\",\"properties\":{\"bid\":46},\"geometry\":null}\n"
             "]}\n");
  FootprintReadOptions options;
  options.id_field = "bid";
  const Result<FootprintSet> r = read_footprints(dir / "p.geojson", options);
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  EXPECT_EQ(r->crs, *parse_crs("EPSG:4326"));  // GeoJSON's implied CRS
  ASSERT_EQ(r->footprints.size(), 2u);
  const Footprint& a = r->footprints[0];
  EXPECT_EQ(a.id, "42");
  EXPECT_EQ(a.height, 12.5);
  EXPECT_EQ(a.facade_kind, "planar");
  ASSERT_EQ(a.polygons.size(), 1u);
  EXPECT_EQ(a.polygons[0].outer, (Ring{{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  EXPECT_EQ(a.polygons[0].holes, (std::vector<Ring>{{{2, 2}, {2, 4}, {4, 4}, {4, 2}}}));
  const Footprint& b = r->footprints[1];
  EXPECT_EQ(b.id, "44");
  EXPECT_TRUE(std::isnan(b.height));
  EXPECT_EQ(b.facade_kind, "");
  ASSERT_EQ(b.polygons.size(), 2u);
  EXPECT_EQ(b.polygons[1].outer, (Ring{{40, 0}, {50, 0}, {50, 5}}));
  EXPECT_EQ(messages(r.diagnostics),
            (std::vector<std::string>{
                "footprint 43: skipped: geometry is a Point, expected Polygon or MultiPolygon",
                "footprint 42: skipped: duplicate id (the first usable feature with it is kept)",
                "footprint with FID 4: skipped: no id",
                "footprint 45: skipped: a ring has 2 distinct points, at least 3 needed",
                "footprint 46: skipped: no geometry",
            }));
  EXPECT_EQ(r.diagnostics.warning_count(), 5u);
  // Line 0: GDAL does not say on which line of the GeoJSON a feature is; the id names it.
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Warning, (dir / "p.geojson").string(), 0));
}

// A GeoJSON feature with a Polygon of the given rings (as JSON coordinate arrays).
std::string polygon_feature(const std::string& id, const std::string& rings) {
  return "{\"type\":\"Feature\",\"properties\":{\"id\":\"" + id +
         "\"},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":[" + rings + "]}}";
}

bool has_point(const std::vector<Point2>& points, const Point2& p) {
  return std::find(points.begin(), points.end(), p) != points.end();
}

TEST(Footprints, InvalidPolygonsAreRepairedOrSkippedWithWarnings) {
  TempDir dir;
  write_text(
      dir / "p.geojson",
      "{\"type\":\"FeatureCollection\",\"features\":[\n" +
          // a bow-tie whose lobes (areas 1 and 4) cross at (1,1): signed area -3
          polygon_feature("bowtie", "[[0,0],[3,3],[3,-1],[0,2],[0,0]]") + ",\n" +
          // a symmetric bow-tie: zero signed area, but two lobes of area 1
          polygon_feature("even", "[[0,0],[2,2],[2,0],[0,2],[0,0]]") + ",\n" +
          // three collinear points: MakeValid collapses the ring to a line
          polygon_feature("flat", "[[0,0],[2,0],[1,0],[0,0]]") + ",\n" +
          polygon_feature("fine", "[[0,0],[4,0],[4,4],[0,4],[0,0]],[[1,1],[1,2],[2,2],[1,1]]") +
          "\n]}\n");
  const Result<FootprintSet> r = read_footprints(dir / "p.geojson");
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  ASSERT_EQ(r->footprints.size(), 3u);

  // Each repaired piece is a counter-clockwise open triangle on the input's points and
  // the crossing point; the areas are those of the lobes.
  auto check_lobes = [](const Footprint& f, const std::vector<Point2>& points,
                        std::vector<double> expected_areas) {
    SCOPED_TRACE(f.id);
    ASSERT_EQ(f.polygons.size(), 2u);
    std::vector<double> areas;
    for (const FootprintPolygon& p : f.polygons) {
      EXPECT_TRUE(p.holes.empty());
      ASSERT_EQ(p.outer.size(), 3u);
      EXPECT_GT(signed_area(p.outer), 0);
      for (const Point2& q : p.outer)
        EXPECT_TRUE(has_point(points, q)) << q[0] << "," << q[1];
      areas.push_back(signed_area(p.outer));
    }
    std::sort(areas.begin(), areas.end());
    ASSERT_EQ(areas.size(), expected_areas.size());
    for (size_t i = 0; i < areas.size(); ++i)
      EXPECT_NEAR(areas[i], expected_areas[i], 1e-12);
  };
  EXPECT_EQ(r->footprints[0].id, "bowtie");
  check_lobes(r->footprints[0], {{0, 0}, {3, 3}, {3, -1}, {0, 2}, {1, 1}}, {1, 4});
  EXPECT_EQ(r->footprints[1].id, "even");
  check_lobes(r->footprints[1], {{0, 0}, {2, 2}, {2, 0}, {0, 2}, {1, 1}}, {1, 1});
  const Footprint& fine = r->footprints[2];
  EXPECT_EQ(fine.id, "fine");
  ASSERT_EQ(fine.polygons.size(), 1u);
  EXPECT_EQ(fine.polygons[0].outer, (Ring{{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  EXPECT_EQ(fine.polygons[0].holes, (std::vector<Ring>{{{1, 1}, {1, 2}, {2, 2}}}));

  // GEOS words the reason ("Self-intersection at or near point 1 1"); the rest is ours.
  const std::vector<std::string> m = messages(r.diagnostics);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(r.diagnostics.warning_count(), 3u);
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Warning, (dir / "p.geojson").string(), 0));
  const std::vector<std::string> repaired = {"bowtie", "even"};
  for (size_t i = 0; i < repaired.size(); ++i) {
    EXPECT_TRUE(m[i].starts_with("footprint " + repaired[i] + ": invalid geometry (")) << m[i];
    EXPECT_NE(m[i].find("ntersection"), std::string::npos) << m[i];
    EXPECT_TRUE(m[i].ends_with(") repaired with MakeValid into 2 polygons")) << m[i];
  }
  EXPECT_TRUE(m[2].starts_with("footprint flat: skipped: invalid geometry (")) << m[2];
  EXPECT_TRUE(
      m[2].ends_with(") and nothing polygonal is left after repairing it with MakeValid "
                     "(it collapses to lines or points)"))
      << m[2];

  // The repaired polygons are valid: written and read again, nothing is said about them.
  ASSERT_TRUE(write_footprints(dir / "r.gpkg", *r).empty());
  const Result<FootprintSet> again = read_footprints(dir / "r.gpkg");
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again.diagnostics.empty()) << messages(again.diagnostics).at(0);
  expect_same(*r, *again);
}

TEST(Footprints, XIsLongitudeEvenWhereTheFileSaysLatitudeFirst) {
  TempDir dir;
  // GML in urn:ogc:def:crs:EPSG::4326 lists latitude first.
  write_text(
      dir / "t.gml",
      "<?xml version=\"1.0\" encoding=\"utf-8\" ?>\n<ogr:FeatureCollection "
      "xmlns:ogr=\"http://ogr.maptools.org/\" xmlns:gml=\"http://www.opengis.net/gml/3.2\">\n"
      "<ogr:featureMember><ogr:b gml:id=\"b.0\"><ogr:geometryProperty><gml:Polygon "
      "srsName=\"urn:ogc:def:crs:EPSG::4326\" gml:id=\"p0\"><gml:exterior><gml:LinearRing>"
      "<gml:posList>48.0 2.0 48.0 2.5 48.25 2.5 48.0 2.0</gml:posList></gml:LinearRing>"
      "</gml:exterior></gml:Polygon></ogr:geometryProperty><ogr:id>a</ogr:id></ogr:b>"
      "</ogr:featureMember>\n</ogr:FeatureCollection>\n");
  const Result<FootprintSet> r = read_footprints(dir / "t.gml");
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  EXPECT_EQ(r->crs, *parse_crs("EPSG:4326"));
  ASSERT_EQ(r->footprints.size(), 1u);
  EXPECT_EQ(r->footprints[0].polygons.at(0).outer, (Ring{{2.0, 48.0}, {2.5, 48.0}, {2.5, 48.25}}));
}

TEST(Footprints, MissingIdFieldListsTheFields) {
  TempDir dir;
  write_text(dir / "p.geojson",
             "{\"type\":\"FeatureCollection\",\"features\":[{\"type\":\"Feature\",\"properties\":"
             "{\"name\":\"x\",\"height\":3.5},\"geometry\":{\"type\":\"Polygon\",\"coordinates\":"
             "[[[0,0],[1,0],[1,1],[0,0]]]}}]}\n");
  const Result<FootprintSet> r = read_footprints(dir / "p.geojson");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().at(0).file, (dir / "p.geojson").string());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, (dir / "p.geojson").string(), 0));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{"layer 'p' has no field 'id' (fields: name, height); name "
                                     "the id field (semanticmesh: --id-field)"});

  FootprintReadOptions real_id;
  real_id.id_field = "height";
  const Result<FootprintSet> real = read_footprints(dir / "p.geojson", real_id);
  EXPECT_TRUE(each_is(real.diagnostics, Severity::Error, (dir / "p.geojson").string(), 0));
  EXPECT_EQ(messages(real.diagnostics),
            std::vector<std::string>{"field 'height' of layer 'p' is of type Real; ids must be a "
                                     "String or Integer field"});
}

TEST(Footprints, WktCrsRoundTripsThroughGdal) {
  TempDir dir;
  FootprintSet set = district(false);
  set.crs = *parse_crs(
      "PROJCS[\"Local TM\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,"
      "298.257223563]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],PROJECTION["
      "\"Transverse_Mercator\"],PARAMETER[\"latitude_of_origin\",0],PARAMETER[\"central_"
      "meridian\",116.3],PARAMETER[\"scale_factor\",1],PARAMETER[\"false_easting\",500000],"
      "PARAMETER[\"false_northing\",0],UNIT[\"metre\",1]]");
  ASSERT_TRUE(write_footprints(dir / "a.gpkg", set).empty());
  const Result<FootprintSet> a = read_footprints(dir / "a.gpkg");
  ASSERT_TRUE(a.ok());
  ASSERT_EQ(a->crs->kind, Crs::Kind::Wkt);
  EXPECT_TRUE(a->crs->wkt.starts_with("PROJCRS[\"Local TM\"")) << a->crs->wkt;
  EXPECT_NE(a->crs->wkt.find("PARAMETER[\"Longitude of natural origin\",116.3,"),
            std::string::npos);
  // The WKT2 read back is accepted for writing again. (Its text is not a fixed point:
  // GDAL adds IDs it recognises, such as the base CRS's EPSG:4326, when storing it.)
  ASSERT_TRUE(write_footprints(dir / "b.gpkg", *a).empty());
  const Result<FootprintSet> b = read_footprints(dir / "b.gpkg");
  ASSERT_TRUE(b.ok());
  ASSERT_EQ(b->crs->kind, Crs::Kind::Wkt);
  EXPECT_NE(b->crs->wkt.find("PARAMETER[\"Longitude of natural origin\",116.3,"),
            std::string::npos);
  EXPECT_EQ(b->footprints[0].polygons, set.footprints[0].polygons);
}

TEST(Footprints, RefusedWritesLeaveNothing) {
  TempDir dir;
  FootprintSet enu = district(false);
  enu.crs = *parse_crs("ENU:48.5,2.25");
  const std::string file = (dir / "f.gpkg").string();
  const Diagnostics refused_enu = write_footprints(dir / "f.gpkg", enu);
  EXPECT_TRUE(each_is(refused_enu, Severity::Error, file, 0));
  EXPECT_EQ(messages(refused_enu),
            std::vector<std::string>{"footprints in an ENU frame (ENU:48.5,2.25) are not "
                                     "supported yet: give them in an EPSG or WKT CRS; nothing was "
                                     "written"});
  FootprintSet bad = district(false);
  bad.footprints[1].id = "b1";
  bad.footprints[0].polygons[0].holes[0].resize(2);
  const Diagnostics refused_bad = write_footprints(dir / "f.gpkg", bad);
  EXPECT_TRUE(each_is(refused_bad, Severity::Error, file, 0));
  EXPECT_EQ(messages(refused_bad),
            (std::vector<std::string>{
                "footprint 'b1' has a ring with fewer than 3 points; nothing was written",
                "footprint 'b1' is there twice (ids are unique); nothing was written"}));
  FootprintSet unknown = district(false);
  unknown.crs = *parse_crs("EPSG:999999");
  const Diagnostics refused_unknown = write_footprints(dir / "f.gpkg", unknown);
  EXPECT_EQ(refused_unknown.error_count(), 1u);
  EXPECT_TRUE(has_error(refused_unknown, file, 0, "GDAL/PROJ do not know the CRS 'EPSG:999999'"));
  EXPECT_TRUE(fs::is_empty(dir.path()));

  const Diagnostics no_folder = write_footprints(dir / "none" / "f.gpkg", district(false));
  EXPECT_EQ(no_folder.error_count(), 1u);
  EXPECT_TRUE(has_error(no_folder, (dir / "none" / "f.gpkg").string(), 0,
                        "cannot create the GeoPackage (is the folder there and writable?)"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Footprints, UnreadableFiles) {
  TempDir dir;
  Result<FootprintSet> r = read_footprints(dir / "none.gpkg");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, (dir / "none.gpkg").string(), 0));
  EXPECT_EQ(
      messages(r.diagnostics),
      std::vector<std::string>{"not found (expected building footprints: GeoPackage, GeoJSON, "
                               "Shapefile, ...)"});
  write_text(dir / "junk.gpkg", "not a geopackage");
  r = read_footprints(dir / "junk.gpkg");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, (dir / "junk.gpkg").string(), 0));
  EXPECT_TRUE(r.diagnostics.items().at(0).message.starts_with(
      "cannot open as GIS vector data (GeoPackage, GeoJSON, Shapefile, ...): "))
      << r.diagnostics.items().at(0).message;
}

}  // namespace
}  // namespace semanticmesh::io
