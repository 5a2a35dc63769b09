#include <gtest/gtest.h>

#include <cstring>

#include "io_test_helpers.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/ply_off.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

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
  EXPECT_TRUE(mentions(cut.diagnostics, "does not match the header"))
      << format(cut.diagnostics.items()[0]);
}

TEST(Ply, HeaderErrorsNameTheirLine) {
  TempDir dir;
  write_text(dir / "a.ply", "plyx\nformat ascii 1.0\n");
  Result<MeshSoup> a = read_ply(dir / "a.ply");
  ASSERT_FALSE(a.ok());
  EXPECT_EQ(a.diagnostics.items()[0].line, 1);
  write_text(dir / "b.ply", "ply\nformat ascii 1.0\nelement vertex many\nend_header\n");
  Result<MeshSoup> b = read_ply(dir / "b.ply");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.diagnostics.items()[0].line, 3);
  write_text(dir / "c.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n");
  EXPECT_TRUE(mentions(read_ply(dir / "c.ply").diagnostics, "no 'end_header'"));
  write_text(dir / "d.ply", "ply\nformat ebcdic 1.0\nend_header\n");
  EXPECT_TRUE(mentions(read_ply(dir / "d.ply").diagnostics, "unknown PLY format"));
}

TEST(Ply, OutOfRangeFaceIndexIsAnError) {
  TempDir dir;
  write_text(dir / "q.ply", std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 9\n");
  Result<MeshSoup> s = read_ply(dir / "q.ply");
  ASSERT_FALSE(s.ok());
  EXPECT_TRUE(mentions(s.diagnostics, "uses vertex 9, but there are only 4"));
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
    EXPECT_TRUE(mentions(r.diagnostics, c.says)) << c.header << "\n"
                                                 << format(r.diagnostics.items()[0]);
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
  EXPECT_TRUE(mentions(huge.diagnostics, "does not match the header"));
  EXPECT_TRUE(mentions(huge.diagnostics,
                       "face 0: list vertex_indices of length 4294967295, more than the rest"))
      << format(huge.diagnostics.items()[0]);

  const Result<MeshSoup> negative = parse_ply(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list int int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n-1 0 1 2\n",
      "neg.ply");
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.diagnostics.items()[0].line, 13);
  EXPECT_TRUE(
      mentions(negative.diagnostics, "face 0, property vertex_indices: a list of negative"));
}

TEST(Ply, AsciiValueThatIsNotANumberOfItsTypeNamesItsLine) {
  const Result<MeshSoup> r =
      parse_ply(std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 x 0\n0 1 0\n3 0 1 2\n", "a.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items()[0].line, 13);
  EXPECT_EQ(r.diagnostics.items()[0].message,
            "vertex 2, property y: 'x' is not a number of type float");
  const Result<MeshSoup> big =
      parse_ply(std::string(kAsciiHeader) + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n300 0 1 2\n", "b.ply");
  ASSERT_FALSE(big.ok());
  EXPECT_TRUE(mentions(big.diagnostics, "'300' is not an integer of type uchar"));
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
  EXPECT_FALSE(read_off(dir / "bad.off").ok());
  write_text(dir / "short.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n");
  EXPECT_FALSE(read_off(dir / "short.off").ok());
}

TEST(MeshFile, DispatchesOnExtensionAndRefusesUnknownOnes) {
  TempDir dir;
  write_text(dir / "x.stl", "solid");
  EXPECT_TRUE(mentions(read_mesh(dir / "x.stl").diagnostics, "unknown mesh format '.stl'"));
  EXPECT_TRUE(mentions(read_mesh(dir / "none.obj").diagnostics, "no such file"));
  EXPECT_EQ(format_of("A.OBJ"), MeshFormat::Obj);
  EXPECT_TRUE(write_mesh(testing::grid_soup(1, 1), dir / "x.ply").has_errors());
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
