#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "io_test_helpers.hpp"
#include "semanticmesh/io/placements.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using testing::each_is;
using testing::has_error;
using testing::has_warning;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

Placement window(const std::string& id) {
  Placement p;
  p.id = id;
  p.building = "b7";
  p.component = "window";
  p.centre = {512345.123456789, 3456789.987654321, 0.1 + 0.2};
  p.normal = {0, -1, 0};
  p.up = {0, 0, 1};
  p.width = 1.2;
  p.height = 1.5;
  return p;
}

PlacementSet awkward_set() {
  PlacementSet set;
  set.crs = *parse_crs("EPSG:32650");
  Placement a = window("w1");
  a.depth = 0.25;
  a.expect = "fuse";
  a.reason = "planar facade, \"clear\" of edges";
  Placement b = window("d1");
  b.building.clear();
  b.component = "door";
  b.centre = {-0.0, 1e-300, 4.35e-300};
  b.normal = {1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0};  // not unit on purpose: kept as written
  b.up = {0, 0, 2};
  b.width = 0.1 + 0.7;
  b.height = 2.0000000000000004;
  b.expect = "reject";
  set.placements = {a, b};
  return set;
}

TEST(Placements, ExactTextKeyOrderAndOneFeaturePerLine) {
  PlacementSet set;
  set.crs = *parse_crs("EPSG:32650");
  Placement p = window("w1");
  p.depth = 0.2;
  p.expect = "fuse";
  p.reason = "ok";
  set.placements = {p};
  EXPECT_EQ(format_placements(set),
            "{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":"
            "\"urn:ogc:def:crs:EPSG::32650\"}},\"features\":[\n"
            "{\"type\":\"Feature\",\"geometry\":{\"type\":\"Point\",\"coordinates\":[512345."
            "123456789,3456789.987654321,0.30000000000000004]},\"properties\":{\"id\":\"w1\","
            "\"building\":\"b7\",\"component\":\"window\",\"normal\":[0.0,-1.0,0.0],\"up\":[0.0,"
            "0.0,1.0],\"width\":1.2,\"height\":1.5,\"depth\":0.2,\"expect\":\"fuse\",\"reason\":"
            "\"ok\"}}\n]}\n");
  EXPECT_EQ(format_placements(PlacementSet{}),
            "{\"type\":\"FeatureCollection\",\"features\":[]}\n");
}

TEST(Placements, RoundTripIsBitExactAndDeterministic) {
  TempDir dir;
  const PlacementSet set = awkward_set();
  ASSERT_TRUE(write_placements(dir / "a.geojson", set).empty());
  ASSERT_TRUE(write_placements(dir / "b.geojson", set).empty());
  EXPECT_EQ(read_text(dir / "a.geojson"), read_text(dir / "b.geojson"));
  EXPECT_FALSE(std::filesystem::exists(dir / "a.geojson.part"));

  const Result<PlacementSet> back = read_placements(dir / "a.geojson");
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back.diagnostics.empty());
  EXPECT_EQ(back->crs, set.crs);
  ASSERT_EQ(back->placements, set.placements);  // operator== on doubles: bit-exact values
  EXPECT_TRUE(std::signbit(back->placements[1].centre[0]));
  EXPECT_EQ(back->placements[0].centre[2], 0.1 + 0.2);
  EXPECT_EQ(back->placements[0].centre[0], 512345.123456789);
  EXPECT_EQ(back->placements[1].up, (Vec3{0, 0, 2}));  // not normalised
  EXPECT_FALSE(back->placements[1].depth.has_value());
  // Writing what was read gives the same bytes.
  EXPECT_EQ(format_placements(*back), read_text(dir / "a.geojson"));
}

TEST(Placements, CrsForms) {
  TempDir dir;
  auto crs_of = [&](const std::string& crs_json) {
    write_text(dir / "p.geojson",
               "{\"type\": \"FeatureCollection\", " + crs_json + "\"features\": []}");
    return read_placements(dir / "p.geojson");
  };
  auto named = [](const std::string& name) {
    return "\"crs\": {\"type\": \"name\", \"properties\": {\"name\": \"" + name + "\"}}, ";
  };
  EXPECT_EQ(crs_of(named("urn:ogc:def:crs:EPSG::32650"))->crs, *parse_crs("EPSG:32650"));
  EXPECT_EQ(crs_of(named("urn:ogc:def:crs:EPSG:6.6:4326"))->crs, *parse_crs("EPSG:4326"));
  EXPECT_EQ(crs_of(named("EPSG:32650"))->crs, *parse_crs("EPSG:32650"));
  EXPECT_EQ(crs_of(named("ENU:48.5,2.25"))->crs, *parse_crs("ENU:48.5,2.25"));
  EXPECT_FALSE(crs_of("")->crs.has_value());
  EXPECT_FALSE(crs_of("\"crs\": null, ")->crs.has_value());

  const std::string file = (dir / "p.geojson").string();
  const Result<PlacementSet> bad = crs_of(named("urn:ogc:def:crs:OGC:1.3:CRS84"));
  ASSERT_FALSE(bad.ok());
  EXPECT_TRUE(each_is(bad.diagnostics, Severity::Error, file, 0));
  EXPECT_EQ(messages(bad.diagnostics),
            std::vector<std::string>{
                "crs name 'urn:ogc:def:crs:OGC:1.3:CRS84' is not understood: unknown SRS "
                "'urn:ogc:def:crs:OGC:1.3:CRS84': expected EPSG:<code>, ENU:<lat>,<lon> or a "
                "WKT definition (or urn:ogc:def:crs:EPSG::<code>)"});
  const Result<PlacementSet> link = crs_of("\"crs\": {\"type\": \"link\"}, ");
  ASSERT_FALSE(link.ok());
  EXPECT_TRUE(has_error(link.diagnostics, file, 0,
                        "\"crs\" must be {\"type\": \"name\", \"properties\": {\"name\": "));

  // ENU and WKT are written as the name itself and read back.
  PlacementSet enu;
  enu.crs = *parse_crs("ENU:48.7767,2.2994");
  EXPECT_NE(format_placements(enu).find("\"name\":\"ENU:48.7767,2.2994\""), std::string::npos);
  ASSERT_TRUE(write_placements(dir / "enu.geojson", enu).empty());
  EXPECT_EQ(read_placements(dir / "enu.geojson")->crs, enu.crs);
  PlacementSet wkt;
  wkt.crs = *parse_crs(
      "GEOGCS[\"x\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\",6378137,298.257223563]],"
      "PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]]");
  ASSERT_TRUE(write_placements(dir / "wkt.geojson", wkt).empty());
  EXPECT_EQ(read_placements(dir / "wkt.geojson")->crs, wkt.crs);
}

TEST(Placements, FileLevelErrors) {
  TempDir dir;
  const std::string file = (dir / "p.geojson").string();
  write_text(dir / "p.geojson",
             "{\n  \"type\": \"FeatureCollection\",\n  \"features\": [\n    {\"type\": "
             "\"Feature\",}\n  ]\n}\n");
  Result<PlacementSet> r = read_placements(dir / "p.geojson");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.items().size(), 1u);
  EXPECT_EQ(r.diagnostics.items()[0].file, file);
  EXPECT_EQ(r.diagnostics.items()[0].line, 4);
  EXPECT_EQ(r.diagnostics.items()[0].severity, Severity::Error);
  EXPECT_EQ(r.diagnostics.items()[0].message,
            "JSON syntax error: syntax error while parsing object key - unexpected '}'; expected "
            "string literal");

  write_text(dir / "p.geojson", "{\"type\": \"FeatureCollection\",\n\"features\": [\n");
  r = read_placements(dir / "p.geojson");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().at(0).line, 3);
  EXPECT_TRUE(has_error(r.diagnostics, file, 3, "JSON syntax error: "));

  write_text(dir / "p.geojson", "{\"type\": \"Feature\"}");
  r = read_placements(dir / "p.geojson");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, file, 0));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{"not a GeoJSON FeatureCollection (expected {\"type\": "
                                     "\"FeatureCollection\", \"features\": [...]})"});

  write_text(dir / "p.geojson", "{\"type\": \"FeatureCollection\"}");
  r = read_placements(dir / "p.geojson");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, file, 0));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{"the FeatureCollection has no \"features\" array (write "
                                     "\"features\": [] for none)"});

  // JSON has no NaN or infinity; a number too large for a double fails the file.
  write_text(dir / "p.geojson", "{\"type\": \"FeatureCollection\",\n\"features\": [\n1e999]}");
  r = read_placements(dir / "p.geojson");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().at(0).line, 3);
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, file, 3));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{"JSON error: number overflow parsing '1e999' (numbers must "
                                     "fit in a double)"});

  r = read_placements(dir / "missing.geojson");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().at(0).file, (dir / "missing.geojson").string());
  EXPECT_TRUE(has_error(r.diagnostics, (dir / "missing.geojson").string(), 0,
                        "cannot open: No such file or directory"));
}

TEST(Placements, BadFeaturesAreSkippedWithWarnings) {
  TempDir dir;
  const std::string good =
      "\"component\": \"window\", \"normal\": [0, -1, 0], \"up\": [0, 0, 1], \"width\": 1, "
      "\"height\": 2";
  auto feature = [&](const std::string& coordinates, const std::string& props) {
    return "{\"type\": \"Feature\", \"geometry\": {\"type\": \"Point\", \"coordinates\": " +
           coordinates + "}, \"properties\": {" + props + "}}";
  };
  const std::vector<std::string> features = {
      feature("[1, 2, 3]", "\"id\": \"ok1\", \"building\": null, \"depth\": null, " + good),
      feature("[1, 2]", "\"id\": \"flat\", " + good),
      feature("[1, 2, 3]", good),
      feature("[1, 2, 3]", "\"id\": \"ok1\", " + good),
      feature("[1, 2, 3]",
              "\"id\": \"zero\", \"component\": \"window\", \"normal\": [0, 0, 0], "
              "\"up\": [0, 0, 1], \"width\": 1, \"height\": 2"),
      feature("[1, 2, 3]",
              "\"id\": \"nocomp\", \"normal\": [0, -1, 0], \"up\": [0, 0, 1], "
              "\"width\": 1, \"height\": 2"),
      feature("[1, 2, 3]",
              "\"id\": \"strw\", \"component\": \"window\", \"normal\": [0, -1, 0], "
              "\"up\": [0, 0, 1], \"width\": \"1\", \"height\": 2"),
      feature("[1, 2, 3]",
              "\"id\": \"up2\", \"component\": \"window\", \"normal\": [0, -1, 0], "
              "\"up\": [0, 1], \"width\": 1, \"height\": 2"),
      feature("[1, 2, 3]", "\"id\": \"exp\", \"expect\": \"maybe\", " + good),
      "{\"type\": \"Feature\", \"geometry\": {\"type\": \"LineString\", \"coordinates\": []}, "
      "\"properties\": {\"id\": \"line\"}}",
      "42",
      feature("[1, 2, 3]", "\"id\": 7, " + good),
      feature("[1, 2, 3]",
              "\"id\": \"ok2\", \"extra\": {\"a\": 1}, \"width\": 1, \"height\": 2, "
              "\"component\": \"door\", \"normal\": [1, 0, 0], \"up\": [0, 0, 1]"),
  };
  std::string text = "{\"type\": \"FeatureCollection\", \"features\": [\n";
  for (size_t i = 0; i < features.size(); ++i) {
    text += i ? ",\n" : "";
    text += features[i];
  }
  write_text(dir / "p.geojson", text + "\n]}\n");

  const Result<PlacementSet> r = read_placements(dir / "p.geojson");
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.diagnostics.has_errors());
  ASSERT_EQ(r->placements.size(), 2u);
  EXPECT_EQ(r->placements[0].id, "ok1");
  EXPECT_EQ(r->placements[0].building, "");
  EXPECT_EQ(r->placements[0].width, 1.0);
  EXPECT_EQ(r->placements[0].centre, (Vec3{1, 2, 3}));
  EXPECT_EQ(r->placements[1].id, "ok2");
  EXPECT_EQ(r->placements[1].component, "door");
  EXPECT_EQ(
      messages(r.diagnostics),
      (std::vector<std::string>{
          "placement flat: skipped: the Point has 2 coordinates (2D); a placement needs x, y, "
          "z",
          "placement features[2]: skipped: no id (a string)",
          "placement ok1: skipped: duplicate id (features[0] has it too and is kept)",
          "placement zero: skipped: normal is zero-length (it must point out of the facade)",
          "placement nocomp: skipped: no component (a string)",
          "placement strw: skipped: width is a string, expected a number",
          "placement up2: skipped: up: expected an array of 3 numbers, got an array of 2 "
          "values",
          "placement exp: skipped: expect is 'maybe', expected \"fuse\" or \"reject\"",
          "placement line: skipped: geometry is not a Point with coordinates",
          "placement features[10]: skipped: the feature is a number, expected an object",
          "placement features[11]: skipped: id is a number, expected a string",
      }));
  // Line 0: a skipped feature is named by its id or index, not by its line.
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Warning, (dir / "p.geojson").string(), 0));
  // Every skipped feature is kept for the report: its index, what was legible, the reason.
  ASSERT_EQ(r->unread.size(), 11u);
  EXPECT_EQ(r->unread[0].feature, 1u);
  EXPECT_EQ(r->unread[0].id, "flat");
  EXPECT_EQ(r->unread[0].component, "window");
  EXPECT_EQ(r->unread[1].feature, 2u);
  EXPECT_EQ(r->unread[1].id, "");
  EXPECT_EQ(r->unread[1].reason, "no id (a string)");
  EXPECT_EQ(r->unread[10].feature, 11u);
  EXPECT_EQ(r->unread[10].id, "");
}

// Python's json writes NaN and Infinity: each costs its own placement, not the file; the
// same words inside strings are left alone.
TEST(Placements, NanAndInfinityTokensSkipOnlyTheirPlacement) {
  TempDir dir;
  const std::string rest = "\"up\": [0, 0, 1], \"width\": 1, \"height\": 2";
  auto feature = [&](const std::string& id, const std::string& centre, const std::string& normal) {
    return "{\"type\": \"Feature\", \"geometry\": {\"type\": \"Point\", \"coordinates\": " +
           centre + "}, \"properties\": {\"id\": \"" + id +
           "\", \"component\": \"NaN Infinity\", \"normal\": " + normal + ", " + rest + "}}";
  };
  write_text(dir / "p.geojson", "{\"type\": \"FeatureCollection\", \"features\": [\n" +
                                    feature("ok", "[1, 2, 3]", "[0, -1, 0]") + ",\n" +
                                    feature("nan", "[1, 2, 3]", "[NaN, -1, 0]") + ",\n" +
                                    feature("inf", "[1, -Infinity, 3]", "[0, -1, 0]") + ",\n" +
                                    feature("NaN", "[1, 2, 3]", "[0,-1,Infinity]") + "\n]}\n");
  const Result<PlacementSet> r = read_placements(dir / "p.geojson");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r->placements.size(), 1u);
  EXPECT_EQ(r->placements[0].component, "NaN Infinity");
  EXPECT_EQ(messages(r.diagnostics),
            (std::vector<std::string>{
                "NaN or Infinity is not JSON (Python's json writes it for non-finite floats); "
                "read as a non-finite number, which leaves its placement out",
                "placement nan: skipped: normal: expected 3 numbers, element 0 is NaN (not "
                "finite)",
                "placement inf: skipped: coordinates: expected 3 numbers, element 1 is "
                "-Infinity (not finite)",
                "placement NaN: skipped: normal: expected 3 numbers, element 2 is Infinity (not "
                "finite)",
            }));
  EXPECT_EQ(r.diagnostics.items().front().line, 3);
  const std::string file = (dir / "p.geojson").string();
  EXPECT_EQ(r.diagnostics.warning_count(), 4u);
  EXPECT_TRUE(has_warning(r.diagnostics, file, 3, "NaN or Infinity is not JSON"));
  for (const std::string id : {"nan", "inf", "NaN"})
    EXPECT_TRUE(has_warning(r.diagnostics, file, 0, "placement " + id + ": skipped: "));
  ASSERT_EQ(r->unread.size(), 3u);
  EXPECT_EQ(r->unread[2].id, "NaN");
  EXPECT_EQ(r->unread[2].feature, 3u);
}

TEST(Placements, WriteRefusesWhatReadWouldSkip) {
  TempDir dir;
  PlacementSet set;
  set.placements = {window("a"), window("a"), window(""), window("n"), window("z")};
  set.placements[3].width = std::numeric_limits<double>::quiet_NaN();
  set.placements[4].normal = {0, 0, 0};
  const Diagnostics d = write_placements(dir / "p.geojson", set);
  EXPECT_EQ(messages(d), (std::vector<std::string>{
                             "placement a: duplicate id (placements[0] has it too); nothing was "
                             "written",
                             "placement placements[2]: id is empty; nothing was written",
                             "placement n: width is not finite; nothing was written",
                             "placement z: normal is zero-length (it must point out of the "
                             "facade); nothing was written",
                         }));
  EXPECT_EQ(d.error_count(), 4u);
  EXPECT_TRUE(each_is(d, Severity::Error, (dir / "p.geojson").string(), 0));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace semanticmesh::io
