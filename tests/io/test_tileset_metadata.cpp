#include <gtest/gtest.h>

#include <cmath>

#include "semanticmesh/io/tileset_metadata.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using testing::has_error;
using testing::has_warning;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

// The only diagnostic of a failed read, an error.
Diagnostic only_error(const Result<LocalFrame>& r) {
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().size(), 1u);
  EXPECT_EQ(r.diagnostics.error_count(), 1u);
  return r.diagnostics.items().empty() ? Diagnostic{} : r.diagnostics.items()[0];
}

Result<LocalFrame> read_text_as_metadata(const TempDir& dir, const std::string& text) {
  write_text(dir / "metadata.xml", text);
  return read_tileset_metadata(dir / "metadata.xml");
}

TEST(TilesetMetadata, WritesContextCaptureLayoutAndReadsItBackBitExact) {
  TempDir dir;
  const LocalFrame frame{*parse_crs("EPSG:32650"), {512345.123456789, 0.1 + 0.2, -0.0}};
  ASSERT_TRUE(write_tileset_metadata(dir / "metadata.xml", frame).empty());
  EXPECT_EQ(read_text(dir / "metadata.xml"),
            "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<ModelMetadata version=\"1\">\n"
            "\t<SRS>EPSG:32650</SRS>\n\t<SRSOrigin>512345.123456789,0.30000000000000004,-0</"
            "SRSOrigin>\n\t<Texture>\n\t\t<ColorSource>Visible</ColorSource>\n\t</Texture>\n"
            "</ModelMetadata>\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "metadata.xml.part"));
  const Result<LocalFrame> back = read_tileset_metadata(dir / "metadata.xml");
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back.diagnostics.empty());
  EXPECT_EQ(*back, frame);
  EXPECT_TRUE(std::signbit(back->origin[2]));
}

TEST(TilesetMetadata, WktIsEscapedOnWriteAndUnescapedOnRead) {
  TempDir dir;
  LocalFrame frame;
  frame.crs.kind = Crs::Kind::Wkt;
  // A WKT PROJ takes (read checks that it knows the CRS), its name full of XML's specials.
  frame.crs.wkt =
      "PROJCS[\"Local <a> & 'b'\",GEOGCS[\"WGS 84\",DATUM[\"WGS_1984\",SPHEROID[\"WGS 84\","
      "6378137,298.257223563]],PRIMEM[\"Greenwich\",0],UNIT[\"degree\",0.0174532925199433]],"
      "PROJECTION[\"Transverse_Mercator\"],PARAMETER[\"latitude_of_origin\",0],"
      "PARAMETER[\"central_meridian\",117],PARAMETER[\"scale_factor\",0.9996],"
      "PARAMETER[\"false_easting\",500000],PARAMETER[\"false_northing\",0],UNIT[\"metre\",1]]";
  frame.origin = {1, 2, 3};
  ASSERT_TRUE(write_tileset_metadata(dir / "metadata.xml", frame).empty());
  const std::string text = read_text(dir / "metadata.xml");
  EXPECT_NE(text.find("<SRS>PROJCS[&quot;Local &lt;a&gt; &amp; &apos;b&apos;&quot;,GEOGCS[&quot;"
                      "WGS 84&quot;,DATUM[&quot;WGS_1984&quot;"),
            std::string::npos)
      << text;
  const Result<LocalFrame> back = read_tileset_metadata(dir / "metadata.xml");
  ASSERT_TRUE(back.ok()) << back.diagnostics.items().front().message;
  EXPECT_EQ(*back, frame);
}

TEST(TilesetMetadata, AnSrsProjDoesNotKnowIsAnErrorOnItsLine) {
  TempDir dir;
  write_text(dir / "metadata.xml",
             "<?xml version=\"1.0\"?>\n<ModelMetadata version=\"1\">\n\t<SRS>EPSG:999999</SRS>\n"
             "</ModelMetadata>\n");
  const Result<LocalFrame> r = read_tileset_metadata(dir / "metadata.xml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.items().size(), 1u);
  EXPECT_TRUE(has_error(r.diagnostics, (dir / "metadata.xml").string(), 3,
                        "<SRS>: PROJ does not know the CRS 'EPSG:999999' ("));
  EXPECT_EQ(r.diagnostics.items()[0].line, 3);
  EXPECT_TRUE(r.diagnostics.items()[0].message.starts_with(
      "<SRS>: PROJ does not know the CRS 'EPSG:999999' ("))
      << r.diagnostics.items()[0].message;
}

TEST(TilesetMetadata, EnuRoundTrip) {
  TempDir dir;
  const LocalFrame frame{*parse_crs("ENU:48.7767,2.2994"), {0, 0, 0}};
  ASSERT_TRUE(write_tileset_metadata(dir / "metadata.xml", frame).empty());
  const Result<LocalFrame> back = read_tileset_metadata(dir / "metadata.xml");
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->crs.kind, Crs::Kind::Enu);
  EXPECT_EQ(back->crs.lat, 48.7767);
  EXPECT_EQ(back->crs.lon, 2.2994);
}

TEST(TilesetMetadata, TolerantReading) {
  TempDir dir;
  // BOM, CRLF, comments (one holding a fake SRS), a DOCTYPE, attributes with '>' in
  // quotes, unknown and self-closing elements, entities, no SRSOrigin.
  const Result<LocalFrame> r = read_text_as_metadata(
      dir,
      "\xEF\xBB\xBF<?xml version=\"1.0\"?>\r\n<!DOCTYPE x [ <!ENTITY a \"b\"> ]>\r\n"
      "<!-- <SRS>EPSG:1</SRS> -->\r\n<ModelMetadata version=\"1\" note=\"a > b\">\r\n"
      "  <Empty/>\r\n  <Texture><ColorSource>Visible</ColorSource></Texture>\r\n"
      "  <SRS>\r\n    EPSG:&#51;2650 <!-- UTM 50N -->\r\n  </SRS>\r\n</ModelMetadata>\r\n");
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  EXPECT_TRUE(r.diagnostics.empty());
  EXPECT_EQ(r->crs.kind, Crs::Kind::Epsg);
  EXPECT_EQ(r->crs.epsg, 32650);
  EXPECT_EQ(r->origin, (Vec3{0, 0, 0}));

  const Result<LocalFrame> cdata = read_text_as_metadata(
      dir,
      "<ModelMetadata><SRS><![CDATA[ENU:1,2]]></SRS><SRSOrigin>1 2 3</SRSOrigin>"
      "<SRS>EPSG:4326</SRS></ModelMetadata>");
  ASSERT_TRUE(cdata.ok());
  EXPECT_EQ(cdata->crs, *parse_crs("ENU:1,2"));
  EXPECT_EQ(cdata->origin, (Vec3{1, 2, 3}));
  ASSERT_EQ(cdata.diagnostics.warning_count(), 1u);
  EXPECT_EQ(cdata.diagnostics.items()[0].message,
            "second <SRS> ignored (the one at line 1 is used)");
  EXPECT_TRUE(
      has_warning(cdata.diagnostics, (dir / "metadata.xml").string(), 1, "second <SRS> ignored"));
}

// Bounded on purpose: the tree is freed recursively (a depth without bound overflows the
// stack), and a line is counted from the start (one warning for all repeats, not each).
TEST(TilesetMetadata, DeepNestingIsAnErrorAndRepeatsOneWarning) {
  TempDir dir;
  std::string deep = "<ModelMetadata>\n";
  for (int i = 0; i < 200; ++i)
    deep += "<a>";
  const Diagnostic d = only_error(read_text_as_metadata(dir, deep));
  EXPECT_EQ(d.file, (dir / "metadata.xml").string());
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.message, "elements nested more than 100 deep (at <a>): not a tile set metadata file");

  std::string repeated = "<ModelMetadata>\n";
  for (int i = 0; i < 5; ++i)
    repeated += "<SRS>EPSG:4326</SRS>\n";
  const Result<LocalFrame> r = read_text_as_metadata(dir, repeated + "</ModelMetadata>\n");
  ASSERT_TRUE(r.ok());
  ASSERT_EQ(r.diagnostics.items().size(), 1u);
  EXPECT_EQ(r.diagnostics.items()[0].line, 3);
  EXPECT_EQ(r.diagnostics.items()[0].message,
            "second <SRS> ignored (the one at line 2 is used); 3 more after it ignored too");
  EXPECT_TRUE(has_warning(r.diagnostics, (dir / "metadata.xml").string(), 3,
                          "second <SRS> ignored (the one at line 2 is used)"));
}

TEST(TilesetMetadata, MissingFile) {
  TempDir dir;
  const Diagnostic d = only_error(read_tileset_metadata(dir / "missing.xml"));
  EXPECT_EQ(d.file, (dir / "missing.xml").string());
  EXPECT_EQ(d.line, 0);
  EXPECT_EQ(d.message,
            "not found: expected the tile set's metadata.xml (ContextCapture writes it beside the "
            "Data folder)");
}

TEST(TilesetMetadata, ErrorsNameFileAndLine) {
  struct Case {
    std::string text;
    int64_t line;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"<?xml version=\"1.0\"?>\n\n<Other>x</Other>\n", 3,
       "no <ModelMetadata> element (the document is <Other>): not a ContextCapture tile set "
       "metadata file"},
      {"<ModelMetadata>\n\t<SRS>EPSG:32650\n</ModelMetadata>\n", 3,
       "end tag </ModelMetadata> does not match <SRS> opened at line 2; the file is malformed"},
      {"<ModelMetadata>\r\n\t<SRS>EPSG:32650</SRS>\r\n", 1,
       "element <ModelMetadata> is never closed (no </ModelMetadata>): the file is truncated or "
       "malformed"},
      {"<ModelMetadata>\n<SRS>EPSG:1</SRS>\n<!-- x\n", 3,
       "comment is never closed (no '-->'): the file is truncated or malformed"},
      {"<ModelMetadata>\n<SRS EPSG:1</SRS>\n", 2,
       "start tag <SRS is not closed by '>' (truncated file?)"},
      {"<?xml version=\"1.0\"?>\n<ModelMetadata version=\"1\">\n\t<SRSOrigin>1,2,3</SRSOrigin>\n"
       "</ModelMetadata>\n",
       2, "<ModelMetadata> has no <SRS> element: add the tiles' CRS, e.g. <SRS>EPSG:32650</SRS>"},
      {"<ModelMetadata>\r\n\r\n<SRS>UTM50</SRS>\r\n</ModelMetadata>", 3,
       "unknown SRS 'UTM50': expected EPSG:<code>, ENU:<lat>,<lon> or a WKT definition"},
      {"<ModelMetadata>\n<SRS>EPSG:32650</SRS>\n\n<SRSOrigin>512000,3456000</SRSOrigin>\n"
       "</ModelMetadata>\n",
       4,
       "<SRSOrigin>: invalid origin '512000,3456000': expected three finite numbers x,y,z (got 2 "
       "values)"},
  };
  TempDir dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    const Diagnostic d = only_error(read_text_as_metadata(dir, c.text));
    EXPECT_EQ(d.file, (dir / "metadata.xml").string());
    EXPECT_EQ(d.line, c.line);
    EXPECT_EQ(d.message, c.message);
  }
}

TEST(TilesetMetadata, FailedWriteLeavesNothing) {
  TempDir dir;
  const LocalFrame frame{*parse_crs("EPSG:32650"), {1, 2, 3}};
  const Diagnostics d = write_tileset_metadata(dir / "no-such-folder" / "metadata.xml", frame);
  ASSERT_EQ(d.error_count(), 1u);
  EXPECT_TRUE(has_error(d, (dir / "no-such-folder" / "metadata.xml").string(), 0,
                        "cannot write: No such file or directory"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace semanticmesh::io
