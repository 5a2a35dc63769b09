#include <gtest/gtest.h>

#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/mtl.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using testing::has_warning;
using testing::TempDir;
using testing::write_text;

TEST(Mtl, ReadsColourTextureWithOptionsAndKeepsTheRest) {
  TempDir dir;
  ASSERT_TRUE(write_jpeg(dir / "tex file.jpg", ImageRgb(2, 2)).empty());
  write_text(
      dir / "a.mtl",
      "# comment\nnewmtl brick\nNs 10\nKd 0.5 0.25 1\nmap_Kd -s 1 1 1 -clamp on tex file.jpg\n"
      "illum 2\n\nnewmtl glass\nd 0.5\n");
  std::vector<Material> m;
  Diagnostics d;
  read_mtl(dir / "a.mtl", m, d);
  EXPECT_TRUE(d.empty());
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].name, "brick");
  EXPECT_EQ(m[0].diffuse, (std::array<double, 3>{0.5, 0.25, 1}));
  EXPECT_EQ(m[0].texture, "tex file.jpg");
  EXPECT_EQ(m[0].texture_options, "-s 1 1 1 -clamp on");
  EXPECT_EQ(m[0].texture_path, dir / "tex file.jpg");
  EXPECT_EQ(m[0].other_statements, (std::vector<std::string>{"Ns 10", "illum 2"}));
  EXPECT_EQ(m[1].other_statements, std::vector<std::string>{"d 0.5"});
  EXPECT_FALSE(m[1].diffuse.has_value());

  // format -> read gives the same materials.
  write_text(dir / "b.mtl", format_mtl(m, dir.path()));
  std::vector<Material> back;
  read_mtl(dir / "b.mtl", back, d);
  EXPECT_TRUE(d.empty());
  EXPECT_EQ(back, m);
}

// An OBJ written as a bare file name ("out.obj") has an empty parent path: the texture is
// relative to the current directory (this used to throw from fs::absolute).
TEST(Mtl, EmptyOutDirIsTheCurrentDirectory) {
  TempDir dir;
  write_text(dir / "t.jpg", "x");
  Material m;
  m.name = "brick";
  m.texture = "elsewhere/t.jpg";
  m.texture_path = dir / "t.jpg";
  const auto cwd = std::filesystem::current_path();
  std::filesystem::current_path(dir.path());
  const std::string text = format_mtl({m}, std::filesystem::path());
  std::filesystem::current_path(cwd);
  EXPECT_EQ(text, "# written by SemanticMesh\n\nnewmtl brick\nmap_Kd t.jpg\n");
}

TEST(Mtl, ShortOptionsAndWindowsPaths) {
  TempDir dir;
  std::filesystem::create_directories(dir / "maps");
  ASSERT_TRUE(write_jpeg(dir / "maps/t.jpg", ImageRgb(2, 2)).empty());
  write_text(dir / "a.mtl", "newmtl a\nmap_Kd -s 2 maps\\t.jpg\n");
  std::vector<Material> m;
  Diagnostics d;
  read_mtl(dir / "a.mtl", m, d);
  EXPECT_TRUE(d.empty()) << format(d.items().at(0));
  EXPECT_EQ(m.at(0).texture_options, "-s 2");
  EXPECT_EQ(m.at(0).texture_path, dir / "maps/t.jpg");
}

TEST(Mtl, ProblemsAreWarningsWithLines) {
  TempDir dir;
  write_text(dir / "a.mtl", "Kd 1 1 1\nnewmtl a\nKd 1 x 1\nmap_Kd\n");
  std::vector<Material> m;
  Diagnostics d;
  read_mtl(dir / "a.mtl", m, d);
  const std::string file = (dir / "a.mtl").string();
  EXPECT_FALSE(d.has_errors());
  ASSERT_EQ(d.warning_count(), 3u);
  EXPECT_EQ(d.items()[0].line, 1);
  EXPECT_EQ(d.items()[1].line, 3);
  EXPECT_EQ(d.items()[2].line, 4);
  EXPECT_TRUE(has_warning(d, file, 1, "statement before any newmtl ignored"));
  EXPECT_TRUE(has_warning(d, file, 3, "Kd expects three finite numbers"));
  EXPECT_TRUE(has_warning(d, file, 4, "map_Kd without a file name"));
  read_mtl(dir / "missing.mtl", m, d);
  EXPECT_FALSE(d.has_errors());
  EXPECT_EQ(d.warning_count(), 4u);
  EXPECT_TRUE(has_warning(d, (dir / "missing.mtl").string(), 0,
                          "cannot open: No such file or directory; its materials will have no "
                          "texture"));
}

}  // namespace
}  // namespace semanticmesh::io
