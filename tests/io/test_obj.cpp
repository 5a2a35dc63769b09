#include <gtest/gtest.h>

#include <cmath>

#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/obj.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using testing::has_error;
using testing::has_warning;
using testing::TempDir;
using testing::write_text;

Result<MeshSoup> parse(const std::string& text, const std::filesystem::path& dir = "/nonexistent") {
  return parse_obj(text, "test.obj", dir);
}

// The first diagnostic of the given severity, or an empty one.
Diagnostic first(const Diagnostics& d, Severity s) {
  for (const Diagnostic& x : d) {
    if (x.severity == s) return x;
  }
  return {};
}

MeshSoup rich_soup() {
  MeshSoup s = testing::grid_soup(3, 2, true, true);
  s.positions[1] = {0.1 + 0.2, 1.0 / 3.0, -0.0};
  s.positions[2] = {512345.123456789, 3456789.987654321, 4.35e-300};
  s.texcoords[0] = {1e-17, 0.999999999999};
  s.normals = {{0, 0, 1}, {0.6, 0.8, 0}};
  s.triangle_normals[0] = {0, 0, 1};
  s.triangle_normals[3] = {1, kNone, 1};
  s.triangle_texcoords[4] = {kNone, kNone, kNone};
  s.face_material[5] = kNone;
  s.face_group[6] = kNone;
  Material plain;
  plain.name = "plain";
  plain.diffuse = std::array<double, 3>{0.25, 0.5, 1.0};
  plain.other_statements = {"Ns 10", "illum 2"};
  s.materials.push_back(plain);
  s.face_material[7] = 1;
  s.frame = LocalFrame{*parse_crs("EPSG:32650"), {512000.5, 3456000.25, 10}};
  return s;
}

void expect_same_mesh(const MeshSoup& a, const MeshSoup& b) {
  ASSERT_EQ(a.positions.size(), b.positions.size());
  for (size_t i = 0; i < a.positions.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::signbit(a.positions[i][k]), std::signbit(b.positions[i][k]));
      EXPECT_EQ(a.positions[i][k], b.positions[i][k]);
    }
  }
  EXPECT_EQ(a.texcoords, b.texcoords);
  EXPECT_EQ(a.normals, b.normals);
  EXPECT_EQ(a.triangles, b.triangles);
  EXPECT_EQ(a.triangle_texcoords, b.triangle_texcoords);
  EXPECT_EQ(a.triangle_normals, b.triangle_normals);
  EXPECT_EQ(a.face_material, b.face_material);
  EXPECT_EQ(a.face_group, b.face_group);
  EXPECT_EQ(a.groups, b.groups);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name);
    EXPECT_EQ(a.materials[i].diffuse, b.materials[i].diffuse);
    EXPECT_EQ(a.materials[i].texture, b.materials[i].texture);
    EXPECT_EQ(a.materials[i].other_statements, b.materials[i].other_statements);
  }
  EXPECT_EQ(a.frame, b.frame);
}

TEST(Obj, RoundTripKeepsEverythingBitExact) {
  TempDir dir;
  ASSERT_TRUE(write_jpeg(dir / "facade.jpg", ImageRgb(2, 2)).empty());  // a whole one
  const MeshSoup original = rich_soup();
  ASSERT_TRUE(write_obj(original, dir / "a.obj").empty());
  Result<MeshSoup> back = read_obj(dir / "a.obj");
  ASSERT_TRUE(back.ok()) << format(back.diagnostics.items().at(0));
  EXPECT_TRUE(back.diagnostics.empty());
  expect_same_mesh(original, *back);
  EXPECT_EQ(back->material_libraries, std::vector<std::string>{"a.mtl"});
  EXPECT_EQ(back->materials[0].texture_path, dir / "facade.jpg");

  // Writing what was read gives the same bytes: the writer is deterministic.
  ASSERT_TRUE(write_obj(*back, dir / "b.obj").empty());
  const std::string a = testing::read_text(dir / "a.obj");
  std::string b = testing::read_text(dir / "b.obj");
  const auto mtl = b.find("mtllib b.mtl");
  ASSERT_NE(mtl, std::string::npos);
  b.replace(mtl, 12, "mtllib a.mtl");
  EXPECT_EQ(a, b);
}

TEST(Obj, WritesTexturePathsRelativeToTheOutput) {
  TempDir dir;
  std::filesystem::create_directories(dir / "in/tex");
  std::filesystem::create_directories(dir / "out/deep");
  ASSERT_TRUE(write_jpeg(dir / "in/tex/facade.jpg", ImageRgb(2, 2)).empty());
  write_text(dir / "in/m.mtl", "newmtl facade\nmap_Kd tex/facade.jpg\n");
  write_text(dir / "in/m.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl facade\nf 1 2 3\n");
  Result<MeshSoup> in = read_obj(dir / "in/m.obj");
  ASSERT_TRUE(in.ok());
  ASSERT_TRUE(write_obj(*in, dir / "out/deep/m.obj").empty());
  EXPECT_NE(testing::read_text(dir / "out/deep/m.mtl").find("map_Kd ../../in/tex/facade.jpg"),
            std::string::npos);
  Result<MeshSoup> again = read_obj(dir / "out/deep/m.obj");
  ASSERT_TRUE(again.ok());
  EXPECT_TRUE(again.diagnostics.empty());  // the texture is found from the new place
}

TEST(Obj, ReadsNegativeIndicesAndAllCornerForms) {
  Result<MeshSoup> s = parse(
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
      "f -4 -3 -2\nf 1/1 2/2 3/3\nf 1//1 3//1 4//1\nf 1/1/1 2/2/1 3/-1/-1\n");
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->triangles.size(), 4u);
  EXPECT_EQ(s->triangles[0], (Tri{0, 1, 2}));
  EXPECT_EQ(s->triangle_texcoords[0], (Tri{kNone, kNone, kNone}));
  EXPECT_EQ(s->triangle_texcoords[1], (Tri{0, 1, 2}));
  EXPECT_EQ(s->triangle_normals[2], (Tri{0, 0, 0}));
  EXPECT_EQ(s->triangle_texcoords[2], (Tri{kNone, kNone, kNone}));
  EXPECT_EQ(s->triangle_texcoords[3], (Tri{0, 1, 2}));
}

double soup_area(const MeshSoup& s) {
  double area = 0;
  for (const Tri& t : s.triangles) {
    const Vec3 &a = s.positions[t[0]], &b = s.positions[t[1]], &c = s.positions[t[2]];
    area += 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  }
  return area;
}

TEST(Obj, TriangulatesPolygonsConvexOrNot) {
  Result<MeshSoup> quad = parse("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1 4/1\n");
  ASSERT_TRUE(quad.ok());
  EXPECT_EQ(quad->triangles.size(), 2u);
  EXPECT_DOUBLE_EQ(soup_area(*quad), 2.0);
  EXPECT_EQ(quad->triangle_texcoords[1], (Tri{0, 0, 0}));
  // An L-shaped hexagon (area 3): a fan from its first corner would cover the notch.
  Result<MeshSoup> l =
      parse("v 0 0 0\nv 2 0 0\nv 2 1 0\nv 1 1 0\nv 1 2 0\nv 0 2 0\nf 3 4 5 6 1 2\n");
  ASSERT_TRUE(l.ok());
  EXPECT_EQ(l->triangles.size(), 4u);
  EXPECT_DOUBLE_EQ(soup_area(*l), 3.0);  // every triangle positive: none covers the notch
}

TEST(Obj, OutOfRangeIndexNamesTheLine) {
  Result<MeshSoup> s = parse("# a comment\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.diagnostics.error_count(), 1u);
  const Diagnostic e = first(s.diagnostics, Severity::Error);
  EXPECT_EQ(e.file, "test.obj");
  EXPECT_EQ(e.line, 5);
  EXPECT_NE(e.message.find("vertex index 7 is out of range (3 defined before this line)"),
            std::string::npos)
      << e.message;
  EXPECT_EQ(format(e).substr(0, 22), "test.obj:5: error: ver");
}

TEST(Obj, RejectsIndexZeroNonFiniteAndMalformedNumbers) {
  EXPECT_TRUE(has_error(parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n").diagnostics, "test.obj", 4,
                        "vertex index 0 is invalid"));
  Result<MeshSoup> nan = parse("v 0 0 0\nv nan 0 0\nv 0 inf 0\n");
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.diagnostics.error_count(), 2u);
  EXPECT_EQ(first(nan.diagnostics, Severity::Error).line, 2);
  EXPECT_TRUE(has_error(nan.diagnostics, "test.obj", 2, "vertex 2 has a non-finite coordinate"));
  EXPECT_TRUE(has_error(nan.diagnostics, "test.obj", 3, "vertex 3 has a non-finite coordinate"));
  EXPECT_TRUE(
      has_error(parse("v 0 0 zero\n").diagnostics, "test.obj", 1, "malformed number in vertex"));
  EXPECT_TRUE(has_error(parse("v 0 0 0\nf 1 1\n").diagnostics, "test.obj", 2,
                        "face has 2 corners, expected at least 3"));
  EXPECT_TRUE(has_error(parse("v 0 0 0\nf 1/x 1 1\n").diagnostics, "test.obj", 2,
                        "malformed texture index in face corner"));
  EXPECT_TRUE(has_error(parse("v 0 0 0\nvt 0 0\nf 1/2 1/1 1/1\n").diagnostics, "test.obj", 3,
                        "texture coordinate index 2 is out of range"));
}

// A file cut short: what it holds is read, the spoiled last line is not, and the warning
// says geometry is missing (so a district job marks the buildings on it incomplete).
TEST(Obj, ACutShortLastLineIsAnErrorOrIgnoredWithAWarning) {
  const Result<MeshSoup> refused = parse("v 0 0 0\nv 1 0 0\nv 0 1");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(first(refused.diagnostics, Severity::Error).line, 3);
  EXPECT_NE(first(refused.diagnostics, Severity::Error).message.find("cut short"),
            std::string::npos);
  EXPECT_TRUE(has_error(refused.diagnostics, "test.obj", 3,
                        "vertex has 2 coordinates, expected 3 (the file ends in the middle of "
                        "this line: cut short?)"));
  Result<MeshSoup> s = parse_obj("v 0 0 0\nv 1 0 0\nv 0 1", "t.obj", ".", {.read_cut_short = true});
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->positions.size(), 2u);
  const Diagnostic w = first(s.diagnostics, Severity::Warning);
  EXPECT_EQ(w.line, 3);
  EXPECT_EQ(w.lost, Lost::Geometry);
  EXPECT_NE(w.message.find("cut short"), std::string::npos);
  EXPECT_TRUE(has_warning(s.diagnostics, "t.obj", 3,
                          "the file ends in the middle of this line, which is incomplete"));
  // A whole last line without a newline is kept, with a warning that loses nothing (it
  // is what an exporter that omits the final newline writes).
  Result<MeshSoup> kept = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3");
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->face_count(), 1u);
  EXPECT_EQ(kept.diagnostics.worst_loss(), Lost::Nothing);
  EXPECT_TRUE(has_warning(kept.diagnostics, "test.obj", 4,
                          "the file does not end with a line end: if it was cut short"));
}

TEST(Obj, CapsTheListOfErrors) {
  std::string text;
  for (int i = 0; i < 50; ++i)
    text += "v nan 0 0\n";
  Result<MeshSoup> s = parse(text);
  EXPECT_EQ(s.diagnostics.error_count(), 21u);
  EXPECT_TRUE(has_error(s.diagnostics, "test.obj", 20, "vertex 20 has a non-finite coordinate"));
  EXPECT_TRUE(has_error(s.diagnostics, "test.obj", 0, "30 more errors not listed"));
}

TEST(Obj, UnknownStatementsAreWarnedOnceAndSkipped) {
  Result<MeshSoup> s = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\ncurv 0 1\nf 1 2 3\n");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.diagnostics.warning_count(), 2u);
  EXPECT_EQ(first(s.diagnostics, Severity::Warning).line, 4);
  EXPECT_TRUE(has_warning(s.diagnostics, "test.obj", 4, "unsupported statement 'l' skipped"));
  EXPECT_TRUE(has_warning(s.diagnostics, "test.obj", 6, "unsupported statement 'curv' skipped"));
  EXPECT_EQ(s->triangles.size(), 1u);
}

TEST(Obj, HandlesBomAndEveryLineEnding) {
  const std::string body = "v 0 0 0|v 1 0 0|v 0 1 0|g wall|f 1 2 3|";
  for (const std::string eol : {"\n", "\r\n", "\r"}) {
    std::string text = "\xEF\xBB\xBF" + body;
    for (size_t p; (p = text.find('|')) != std::string::npos;)
      text.replace(p, 1, eol);
    Result<MeshSoup> s = parse(text);
    ASSERT_TRUE(s.ok()) << "eol size " << eol.size();
    EXPECT_EQ(s->triangles.size(), 1u);
    EXPECT_EQ(s->groups.at(0).name, "wall");
  }
  Result<MeshSoup> mixed = parse("v 0 0 0\r\nv 1 0 0\rv 0 1 0\nf 1 2 3\r\nf 3 2 1 \n");
  ASSERT_TRUE(mixed.ok());
  EXPECT_EQ(mixed->triangles.size(), 2u);
}

TEST(Obj, GroupsMapToSemanticsAndEmptyGroupsLeaveNoTrace) {
  Result<MeshSoup> s = parse(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\ng unused\ng wall\nf 1 2 3\no window_0003\nf 1 2 3\ng\nf 1 2 3\n");
  ASSERT_TRUE(s.ok());
  ASSERT_EQ(s->groups.size(), 2u);
  EXPECT_EQ(s->groups[0].semantic, SemanticClass::WallSurface);
  EXPECT_EQ(s->groups[1].semantic, SemanticClass::Window);
  EXPECT_EQ(s->groups[1].instance, 3);
  EXPECT_EQ(s->face_group, (std::vector<int32_t>{0, 1, kNone}));
}

TEST(Obj, MissingMaterialLibraryAndTextureAreWarningsWithLines) {
  TempDir dir;
  write_text(dir / "m.obj",
             "mtllib nothere.mtl\nmtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 "
             "3\nusemtl ghost\nf 1 2 3\n");
  write_text(dir / "m.mtl", "newmtl a\nKd 1 0 0\nmap_Kd missing.jpg\n");
  Result<MeshSoup> s = read_obj(dir / "m.obj");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s.diagnostics.error_count(), 0u);
  EXPECT_EQ(s.diagnostics.warning_count(), 3u);
  const auto& w = s.diagnostics.items();
  EXPECT_EQ(w[0].file, (dir / "m.obj").string());
  EXPECT_EQ(w[0].line, 1);
  EXPECT_NE(w[0].message.find("'nothere.mtl' not found"), std::string::npos);
  EXPECT_EQ(w[1].file, (dir / "m.mtl").string());
  EXPECT_EQ(w[1].line, 3);
  EXPECT_NE(w[1].message.find("texture 'missing.jpg'"), std::string::npos);
  EXPECT_EQ(w[2].file, (dir / "m.obj").string());
  EXPECT_EQ(w[2].line, 8);
  EXPECT_NE(w[2].message.find("'ghost' is not defined"), std::string::npos);
  EXPECT_EQ(s->face_material, (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(s->materials[1].name, "ghost");
  // Each says that appearance was lost, so a tile's reader can mark what it cost.
  for (const Diagnostic& d : w)
    EXPECT_EQ(d.lost, Lost::Appearance) << d.message;
}

TEST(Obj, ReadsTheFrameComments) {
  Result<MeshSoup> s = parse("# SRS: EPSG:32650\n# SRSOrigin: 500000.5,4000000,12.25\nv 0 0 0\n");
  ASSERT_TRUE(s.ok());
  ASSERT_TRUE(s->frame.has_value());
  EXPECT_EQ(s->frame->crs.epsg, 32650);
  EXPECT_EQ(s->frame->origin, (Vec3{500000.5, 4000000, 12.25}));
  Result<MeshSoup> half = parse("# SRS: EPSG:32650\nv 0 0 0\n");
  ASSERT_TRUE(half.ok());
  EXPECT_FALSE(half->frame.has_value());
  EXPECT_TRUE(has_warning(half.diagnostics, "test.obj", 1,
                          "frame comment incomplete: '# SRSOrigin:' is missing"));
  EXPECT_TRUE(has_warning(parse("# SRS: UTM50\n").diagnostics, "test.obj", 1, "unknown SRS"));
}

TEST(Obj, ExtraVertexValuesAreWarnedAndIgnored) {
  Result<MeshSoup> s = parse("v 0 0 0 255 0 0\nv 1 0 0 1\n");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->positions[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(s.diagnostics.warning_count(), 1u);
  EXPECT_TRUE(has_warning(s.diagnostics, "test.obj", 1, "extra vertex values (w or colour)"));
}

TEST(Obj, EmptyAndMissingFilesAreErrors) {
  TempDir dir;
  write_text(dir / "empty.obj", "");
  EXPECT_TRUE(has_error(read_obj(dir / "empty.obj").diagnostics, (dir / "empty.obj").string(), 0,
                        "the file is empty (0 bytes)"));
  EXPECT_TRUE(has_error(read_obj(dir / "none.obj").diagnostics, (dir / "none.obj").string(), 0,
                        "cannot open: No such file or directory"));
}

TEST(Obj, AFailedWriteLeavesNothingBehind) {
  TempDir dir;
  const Diagnostics d = write_obj(testing::grid_soup(1, 1), dir / "no/such/folder/x.obj");
  ASSERT_TRUE(d.has_errors());
  EXPECT_NE(d.items()[0].message.find("cannot write"), std::string::npos);
  EXPECT_TRUE(has_error(d, (dir / "no/such/folder/x.obj").string(), 0,
                        "cannot write: No such file or directory"));
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

}  // namespace
}  // namespace semanticmesh::io
