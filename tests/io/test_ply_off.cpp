#include <gtest/gtest.h>

#include <cstring>

#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/ply_off.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using testing::has_error;
using testing::TempDir;
using testing::write_text;

const char* kAsciiHeader =
    "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 4\nproperty float x\n"
    "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
    "end_header\n";

TEST(Ply, ReadsAsciiAndTriangulatesPolygons) {
  TempDir dir;
  write_text(dir / "q.ply", std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  Result<MeshSoup> s = read_ply(dir / "q.ply");
  ASSERT_TRUE(s.ok()) << format(s.diagnostics.items().at(0));
  EXPECT_EQ(s->positions.size(), 4u);
  EXPECT_EQ(s->triangles.size(), 2u);
  EXPECT_EQ(s->positions[2], (Vec3{1, 1, 0}));
}

TEST(Ply, ReadsBinaryLittleEndian) {
  TempDir dir;
  std::string bytes =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 1.5f, 0, 0, 0, 2.25f, 0};
  bytes.append(reinterpret_cast<const char*>(v), sizeof v);
  const unsigned char n = 3;
  const int32_t idx[3] = {0, 1, 2};
  bytes.push_back(static_cast<char>(n));
  bytes.append(reinterpret_cast<const char*>(idx), sizeof idx);
  write_text(dir / "b.ply", bytes);
  Result<MeshSoup> s = read_mesh(dir / "b.ply");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->positions[1], (Vec3{1.5, 0, 0}));
  EXPECT_EQ(s->positions[2], (Vec3{0, 2.25, 0}));
  EXPECT_EQ(s->triangles.at(0), (Tri{0, 1, 2}));

  // Cut the body short: the reader says the body does not match the header.
  write_text(dir / "short.ply", bytes.substr(0, bytes.size() - 10));
  Result<MeshSoup> cut = read_ply(dir / "short.ply");
  ASSERT_FALSE(cut.ok());
  EXPECT_TRUE(has_error(cut.diagnostics, (dir / "short.ply").string(), 0,
                        "the body does not match the header (declares 3 vertices and 1 faces; "
                        "read 3 and 0)"));
}

TEST(Ply, HeaderErrorsNameTheirLine) {
  TempDir dir;
  write_text(dir / "a.ply", "plyx\nformat ascii 1.0\n");
  Result<MeshSoup> a = read_ply(dir / "a.ply");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.diagnostics.items()[0].line, 1);
  EXPECT_TRUE(has_error(a.diagnostics, (dir / "a.ply").string(), 1,
                        "not a PLY file: the first line must be 'ply'"));
  write_text(dir / "b.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n");
  Result<MeshSoup> b = read_ply(dir / "b.ply");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.diagnostics.items()[0].line, 3);
  EXPECT_TRUE(has_error(b.diagnostics, (dir / "b.ply").string(), 3, "malformed element line"));
  write_text(dir / "c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  EXPECT_TRUE(has_error(read_ply(dir / "c.ply").diagnostics, (dir / "c.ply").string(), 4,
                        "PLY header never ends (no 'end_header' line)"));
  write_text(dir / "d.ply", "ply\nformat ebcdic 1.0\nend_header\n");
  EXPECT_TRUE(has_error(read_ply(dir / "d.ply").diagnostics, (dir / "d.ply").string(), 2,
                        "unknown PLY format line 'format ebcdic 1.0'"));
}

TEST(Ply, OutOfRangeFaceIndexIsAnError) {
  TempDir dir;
  write_text(dir / "q.ply", std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 9\n");
  Result<MeshSoup> s = read_ply(dir / "q.ply");
  ASSERT_FALSE(s.ok());
  // Line 0: the face's own line (15) is not named (see to_soup in io/src/ply_off.cpp).
  EXPECT_TRUE(has_error(s.diagnostics, (dir / "q.ply").string(), 0,
                        "face 0 uses vertex 9, but there are only 4"));
}

// What CGAL's reader crashed on or silently misread (tests/fuzz): each is an error that
// names its line now.
TEST(Ply, HeaderMistakesAreErrorsWithTheirLine) {
  struct Case {
    const char* header;  // after "ply\nformat ascii 1.0\n"
    int64_t line;
    const char* says;
  };
  const Case cases[] = {
      {"property float x\nelement vertex 1\n", 3, "property line before any element line"},
      {"element vertex 1\nproperty int64 x\n", 4, "unknown property type 'int64'"},
      {"element vertex 1\nproperty float x\nproperty float x\n", 5,
       "property 'x' is declared twice"},
      {"element vertex 1\nproperty list float int x\n", 4, "must have an integer type"},
      {"element vertex 1\nproperty list uchar float x\nproperty float y\nproperty float z\n", 3,
       "vertex property x is a list"},
      {"element vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face "
       "1\nproperty list uchar float vertex_indices\n",
       7, "must be a list of integers"},
      {"element vertex 1\nproperty float x\nproperty float y\nproperty float z\nelement face "
       "1\nproperty uchar flags\n",
       7, "the face element has no property vertex_indices"},
      {"element vertex 0\nelement vertex 1\n", 4, "a second vertex element"},
      {"element vertex 99999999999999999999\n", 3, "is too large"},
  };
  for (const Case& c : cases) {
    const std::string text = std::string("ply\nformat ascii 1.0\n") + c.header + "end_header\n";
    const Result<MeshSoup> r = parse_ply(text, "h.ply");
    ASSERT_FALSE(r.ok()) << c.header;
    EXPECT_EQ(r.diagnostics.items()[0].line, c.line) << c.header;
    EXPECT_TRUE(has_error(r.diagnostics, "h.ply", c.line, c.says)) << c.header;
  }
}

TEST(Ply, ReadsIntegerPositionsBigEndianAndSkipsOtherElements) {
  std::string bytes =
      "ply\nformat binary_big_endian 1.0\nelement camera 2\nproperty list uchar short k\n"
      "element vertex 3\nproperty short x\nproperty short y\nproperty short z\n"
      "element face 1\nproperty list uchar uint vertex_indices\nend_header\n";
  bytes += std::string("\x01\x00\x07", 3) + std::string("\x00", 1);  // k = [7], k = []
  for (const int v : {0, 0, 0, 2, 0, 0, 0, -3, 0}) {
    bytes.push_back(static_cast<char>((v >> 8) & 0xff));
    bytes.push_back(static_cast<char>(v & 0xff));
  }
  bytes += std::string("\x03\0\0\0\0\0\0\0\x01\0\0\0\x02", 13);
  const Result<MeshSoup> s = parse_ply(bytes, "be.ply");
  ASSERT_TRUE(s.ok()) << format(s.diagnostics.items().at(0));
  EXPECT_EQ(s->positions, (std::vector<Vec3>{{0, 0, 0}, {2, 0, 0}, {0, -3, 0}}));
  EXPECT_EQ(s->triangles.at(0), (Tri{0, 1, 2}));
}

TEST(Ply, ListLengthsAreBoundedByTheFileNotAllocated) {
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uint int "
      "vertex_indices\nend_header\n";
  std::string bytes = header + std::string(36, '\0') + std::string("\xff\xff\xff\xff", 4);
  const Result<MeshSoup> huge = parse_ply(bytes, "huge.ply");
  ASSERT_FALSE(huge.ok());
  EXPECT_TRUE(has_error(huge.diagnostics, "huge.ply", 0, "does not match the header"));
  EXPECT_TRUE(has_error(huge.diagnostics, "huge.ply", 0,
                        "face 0: list vertex_indices of length 4294967295, more than the rest"));

  const Result<MeshSoup> negative = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n",
      "neg.ply");
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.diagnostics.items()[0].line, 13);
  EXPECT_TRUE(has_error(negative.diagnostics, "neg.ply", 13,
                        "face 0, property vertex_indices: a list of negative length -1"));
}

TEST(Ply, AsciiValueThatIsNotANumberOfItsTypeNamesItsLine) {
  const Result<MeshSoup> r =
      parse_ply(std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "a.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items()[0].file, "a.ply");
  EXPECT_EQ(r.diagnostics.items()[0].line, 13);
  EXPECT_EQ(r.diagnostics.items()[0].message,
            "vertex 2, property y: 'x' is not a number of type float");
  const Result<MeshSoup> big =
      parse_ply(std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n300 0 1 2\n", "b.ply");
  ASSERT_FALSE(big.ok());
  EXPECT_TRUE(has_error(big.diagnostics, "b.ply", 15,
                        "face 0, property vertex_indices: '300' is not an integer of type uchar"));
}

TEST(Off, ReadsAndRejects) {
  TempDir dir;
  write_text(
      dir / "t.off",
      "OFF\n# tetra\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  Result<MeshSoup> s = read_mesh(dir / "t.off");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->positions.size(), 4u);
  EXPECT_EQ(s->triangles.size(), 4u);
  write_text(dir / "bad.off", "NOT\n1 2 3\n");
  const Result<MeshSoup> bad = read_off(dir / "bad.off");
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(has_error(bad.diagnostics, (dir / "bad.off").string(), 1,
                        "not an OFF file: the first word must be OFF"));
  write_text(dir / "short.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n");
  const Result<MeshSoup> cut = read_off(dir / "short.off");
  EXPECT_FALSE(cut.ok());
  // Line 0: CGAL's reader does not say where the body ends (io/src/ply_off.cpp, read_off).
  EXPECT_TRUE(has_error(cut.diagnostics, (dir / "short.off").string(), 0,
                        "malformed or truncated OFF body"));
}

TEST(MeshFile, DispatchesOnExtensionAndRefusesUnknownOnes) {
  TempDir dir;
  write_text(dir / "x.stl", "solid");
  EXPECT_TRUE(has_error(read_mesh(dir / "x.stl").diagnostics, (dir / "x.stl").string(), 0,
                        "unknown mesh format '.stl'"));
  EXPECT_TRUE(has_error(read_mesh(dir / "none.obj").diagnostics, (dir / "none.obj").string(), 0,
                        "no such file"));
  EXPECT_EQ(format_of("A.OBJ"), MeshFormat::Obj);
  EXPECT_TRUE(has_error(write_mesh(testing::grid_soup(1, 1), dir / "x.ply"),
                        (dir / "x.ply").string(), 0, "can only write OBJ (.obj); got '.ply'"));
}

TEST(RealData, SceauxCastleMeshHasItsPublishedCounts) {
  const auto data = testing::shared_data_dir();
  if (data.empty() || !std::filesystem::exists(data / "sceaux/scene_mesh.ply")) {
    GTEST_SKIP() << "../shared/data/sceaux is absent";
  }
  Result<MeshSoup> s = read_mesh(data / "sceaux/scene_mesh.ply");
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->positions.size(), 7378u);
  EXPECT_EQ(s->triangles.size(), 14709u);
}

}  // namespace
}  // namespace semanticmesh::io
