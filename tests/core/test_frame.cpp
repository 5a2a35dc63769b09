#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/text.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

TEST(Frame, ParsesEpsg) {
  const Result<Crs> c = parse_crs(" EPSG:32650 ");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->kind, Crs::Kind::Epsg);
  EXPECT_EQ(c->epsg, 32650);
  EXPECT_EQ(to_string(*c), "EPSG:32650");
  EXPECT_EQ(parse_crs("epsg:4326")->epsg, 4326);
}

// A compound CRS as PROJ writes one: the heights are in the vertical CRS (EGM96 here).
TEST(Frame, ParsesAHorizontalAndAVerticalEpsgCode) {
  const Result<Crs> c = parse_crs("EPSG:32650+5773");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->epsg, 32650);
  EXPECT_EQ(c->vertical_epsg, 5773);
  EXPECT_EQ(to_string(*c), "EPSG:32650+5773");
  EXPECT_EQ(parse_crs(" epsg: 28992 + 5709 ")->vertical_epsg, 5709);
  EXPECT_EQ(parse_crs("EPSG:32650")->vertical_epsg, 0);
}

TEST(Frame, ParsesEnuAndRoundTrips) {
  const Result<Crs> c = parse_crs("ENU:48.7767,2.2994");
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->kind, Crs::Kind::Enu);
  EXPECT_EQ(c->lat, 48.7767);
  EXPECT_EQ(c->lon, 2.2994);
  EXPECT_EQ(*parse_crs(to_string(*c)), *c);
}

TEST(Frame, KeepsWkt) {
  const std::string wkt = "PROJCS[\"WGS 84 / UTM zone 50N\",GEOGCS[\"WGS 84\"]]";
  const Result<Crs> c = parse_crs(wkt);
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->kind, Crs::Kind::Wkt);
  EXPECT_EQ(to_string(*c), wkt);
}

// A text a parser refuses, and what its one error says. A text, not a file: the error
// names no file or line (the reader of the file the text is in adds them).
struct Refused {
  const char* text;
  const char* says;
};

template <class Parse>
void expect_refused(Parse parse, const std::vector<Refused>& cases) {
  for (const Refused& bad : cases) {
    const auto r = parse(bad.text);
    EXPECT_FALSE(r.ok()) << bad.text;
    EXPECT_EQ(r.diagnostics.error_count(), 1u) << bad.text;
    EXPECT_TRUE(testing::has_error(r.diagnostics, "", 0, bad.says));
  }
}

TEST(Frame, RejectsBadSrsWithAMessageThatSaysWhatToWrite) {
  expect_refused(
      parse_crs,
      {
          {"EPSG:abc",
           "invalid EPSG code in SRS 'EPSG:abc': expected EPSG:<positive "
           "integer>"},
          {"EPSG:-5",
           "invalid EPSG code in SRS 'EPSG:-5': expected EPSG:<positive "
           "integer>"},
          {"EPSG:", "invalid EPSG code in SRS 'EPSG:': expected EPSG:<positive integer>"},
          {"EPSG:32650+", "invalid EPSG code in SRS 'EPSG:32650+': expected"},
          {"EPSG:32650+5773+1", "or EPSG:<horizontal>+<vertical>, e.g. EPSG:32650+5773"},
          {"EPSG:+5773", "invalid EPSG code in SRS 'EPSG:+5773'"},
          {"ENU:100,0", "invalid ENU SRS 'ENU:100,0': expected ENU:<lat>,<lon> in degrees"},
          {"ENU:48", "invalid ENU SRS 'ENU:48': expected ENU:<lat>,<lon> in degrees"},
          {"ENU:a,b", "invalid ENU SRS 'ENU:a,b': expected ENU:<lat>,<lon> in degrees"},
          {"UTM50",
           "unknown SRS 'UTM50': expected EPSG:<code>, ENU:<lat>,<lon> or a "
           "WKT definition"},
          {"",
           "unknown SRS '': expected EPSG:<code>, ENU:<lat>,<lon> or a WKT "
           "definition"},
      });
}

TEST(Frame, ParsesOriginsExactly) {
  const Result<Vec3> o = parse_origin("500123.125,3456789.5, -12.75");
  ASSERT_TRUE(o.ok());
  EXPECT_EQ((*o)[0], 500123.125);
  EXPECT_EQ((*o)[1], 3456789.5);
  EXPECT_EQ((*o)[2], -12.75);
  const Vec3 awkward{0.1 + 0.2, 1.0 / 3.0, 4.35e-300};
  EXPECT_EQ(*parse_origin(to_string(awkward)), awkward);
}

TEST(Frame, RejectsOriginsThatAreNotThreeFiniteNumbers) {
  expect_refused(
      parse_origin,
      {
          {"1,2", "invalid origin '1,2': expected three finite numbers x,y,z (got 2 values)"},
          {"1,nan,3",
           "invalid origin '1,nan,3': expected three finite numbers x,y,z (got 3 values)"},
          {"1,2,3,4",
           "invalid origin '1,2,3,4': expected three finite numbers x,y,z (got 4 values)"},
          {"1,2,x", "invalid origin '1,2,x': expected three finite numbers x,y,z (got 3 values)"},
      });
}

TEST(Text, ShortestFormattingReadsBackBitExact) {
  for (double v :
       {0.1, 1.0 / 3.0, -0.0, 1e-310, 1.7976931348623157e308, 123456789.123456789, 5e-324}) {
    double back = 0;
    ASSERT_TRUE(parse_double(format_double(v), back));
    EXPECT_EQ(std::signbit(back), std::signbit(v));
    EXPECT_EQ(back, v);
  }
  EXPECT_EQ(format_double(0.5), "0.5");
  EXPECT_EQ(format_double(3.0), "3");
  double d;
  EXPECT_TRUE(parse_double("+2.5", d));
  EXPECT_EQ(d, 2.5);
  EXPECT_FALSE(parse_double("2.5x", d));
  EXPECT_FALSE(parse_double("", d));
}

}  // namespace
}  // namespace semanticmesh
