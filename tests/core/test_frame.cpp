#include <gtest/gtest.h>

#include <cmath>

#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/text.hpp"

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

TEST(Frame, RejectsBadSrsWithAMessageThatSaysWhatToWrite) {
  for (const char* bad :
       {"EPSG:abc", "EPSG:-5", "EPSG:", "ENU:100,0", "ENU:48", "ENU:a,b", "UTM50", ""}) {
    const Result<Crs> c = parse_crs(bad);
    EXPECT_FALSE(c.ok()) << bad;
    ASSERT_EQ(c.diagnostics.error_count(), 1u) << bad;
    EXPECT_NE(c.diagnostics.items()[0].message.find("expected"), std::string::npos) << bad;
  }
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
  const Result<Vec3> two = parse_origin("1,2");
  ASSERT_FALSE(two.ok());
  EXPECT_NE(two.diagnostics.items()[0].message.find("got 2 values"), std::string::npos);
  EXPECT_FALSE(parse_origin("1,nan,3").ok());
  EXPECT_FALSE(parse_origin("1,2,3,4").ok());
  EXPECT_FALSE(parse_origin("1,2,x").ok());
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
