// tileset.json: 3D Tiles 1.1, read back with nlohmann to check structure and numbers.

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "semanticmesh/io/tileset_json.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

using semanticmesh::testing::each_is;
using semanticmesh::testing::has_error;
using semanticmesh::testing::read_text;
using semanticmesh::testing::TempDir;

// A region root over a leaf building and an internal tile with one more leaf; numbers
// chosen to need all 17 digits.
TilesetNode small_tree() {
  TilesetNode leaf;
  leaf.bounding_volume.kind = TileBoundingVolume::Kind::Box;
  leaf.bounding_volume.box = {0.1, -0.2, 7.000000000000001, 5.5, 0, 0, 0, 4.25, 0, 0, 0, 1.0 / 3.0};
  leaf.transform = std::array<double, 16>{};
  for (int i = 0; i < 16; ++i)
    (*leaf.transform)[i] = std::sqrt(2.0 + i) * (i % 3 == 0 ? -1e-3 : 1.0);
  (*leaf.transform)[12] = -2462105.123456789;
  (*leaf.transform)[13] = 4823112.987654321;
  (*leaf.transform)[14] = 3288765.000000001;
  leaf.content_uri = "buildings/b0001.glb";

  TilesetNode other = leaf;
  other.content_uri = "buildings/b0002.glb";
  other.geometric_error = 0.25;

  TilesetNode inner;
  inner.bounding_volume.kind = TileBoundingVolume::Kind::Region;
  inner.bounding_volume.region = {2.0442, 0.5450, 2.0443, 0.5451, -2.5, 31.75};
  inner.geometric_error = 12.3456789012345;
  inner.children.push_back(other);

  TilesetNode root;
  root.bounding_volume.kind = TileBoundingVolume::Kind::Region;
  root.bounding_volume.region = {2.0441234567890123, 0.544987654321, 2.0443999999999999,
                                 0.54512345,         -3.0,           40.0};
  root.geometric_error = 250.123456789;
  root.children = {leaf, inner};
  return root;
}

nlohmann::json read_json(const std::filesystem::path& path) {
  return nlohmann::json::parse(read_text(path));
}

template <size_t N>
void expect_numbers(const nlohmann::json& j, const std::array<double, N>& values) {
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), N);
  for (size_t i = 0; i < N; ++i) {
    ASSERT_TRUE(j[i].is_number()) << i;
    EXPECT_EQ(j[i].get<double>(), values[i]) << i;  // bit-exact, not near
  }
}

TEST(TilesetJson, WritesTheTreeAsGiven) {
  TempDir dir;
  const TilesetNode root = small_tree();
  TilesetJsonOptions options;
  options.generator = "SemanticMesh test";
  Diagnostics d = write_tileset_json(dir / "tileset.json", root, options);
  ASSERT_FALSE(d.has_errors()) << (d.empty() ? "" : format(d.items()[0]));
  EXPECT_FALSE(std::filesystem::exists(dir / "tileset.json.part"));

  const nlohmann::json j = read_json(dir / "tileset.json");
  EXPECT_EQ(j["asset"]["version"], "1.1");
  EXPECT_EQ(j["asset"]["generator"], "SemanticMesh test");
  EXPECT_EQ(j["geometricError"].get<double>(), root.geometric_error);

  const nlohmann::json& r = j["root"];
  EXPECT_EQ(r["boundingVolume"].size(), 1u);
  expect_numbers(r["boundingVolume"]["region"], root.bounding_volume.region);
  EXPECT_EQ(r["geometricError"].get<double>(), root.geometric_error);
  EXPECT_EQ(r["refine"], "ADD");
  EXPECT_FALSE(r.contains("transform"));
  EXPECT_FALSE(r.contains("content"));
  ASSERT_EQ(r["children"].size(), 2u);

  const nlohmann::json& leaf = r["children"][0];
  expect_numbers(leaf["boundingVolume"]["box"], root.children[0].bounding_volume.box);
  ASSERT_EQ(leaf["transform"].size(), 16u);
  expect_numbers(leaf["transform"], *root.children[0].transform);
  EXPECT_EQ(leaf["content"]["uri"], "buildings/b0001.glb");
  EXPECT_EQ(leaf["geometricError"].get<double>(), 0.0);
  EXPECT_FALSE(leaf.contains("children"));

  const nlohmann::json& inner = r["children"][1];
  expect_numbers(inner["boundingVolume"]["region"], root.children[1].bounding_volume.region);
  EXPECT_EQ(inner["geometricError"].get<double>(), 12.3456789012345);
  ASSERT_EQ(inner["children"].size(), 1u);
  EXPECT_EQ(inner["children"][0]["content"]["uri"], "buildings/b0002.glb");
  EXPECT_EQ(inner["children"][0]["geometricError"].get<double>(), 0.25);
}

TEST(TilesetJson, OptionsSetTheTilesetErrorAndLayout) {
  TempDir dir;
  TilesetJsonOptions options;
  options.geometric_error = 500.0;
  options.indent = -1;
  ASSERT_FALSE(write_tileset_json(dir / "t.json", small_tree(), options).has_errors());
  const std::string text = read_text(dir / "t.json");
  EXPECT_EQ(text.find('\n'), text.size() - 1);  // one line
  const nlohmann::json j = nlohmann::json::parse(text);
  EXPECT_EQ(j["geometricError"].get<double>(), 500.0);
  EXPECT_EQ(j["asset"]["generator"], "SemanticMesh");
  EXPECT_EQ(j["root"]["geometricError"].get<double>(), 250.123456789);
}

TEST(TilesetJson, ReplaceRefinementIsWritten) {
  TempDir dir;
  TilesetNode root = small_tree();
  root.refine = TileRefine::Replace;
  ASSERT_FALSE(write_tileset_json(dir / "t.json", root).has_errors());
  EXPECT_EQ(read_json(dir / "t.json")["root"]["refine"], "REPLACE");
}

TEST(TilesetJson, BadNumbersAreRefusedAndNothingIsWritten) {
  TempDir dir;
  TilesetNode root = small_tree();
  (*root.children[1].children[0].transform)[5] = std::nan("");
  root.children[1].bounding_volume.region[1] = 0.6;  // south above north
  root.geometric_error = -1;
  Diagnostics d = write_tileset_json(dir / "t.json", root);
  EXPECT_EQ(d.error_count(), 4u);  // the tileset's error is the root's too
  const std::string file = (dir / "t.json").string();
  EXPECT_TRUE(each_is(d, Severity::Error, file, 0));
  EXPECT_TRUE(
      has_error(d, file, 0, "root.children[1].children[0]: a transform number is not finite"));
  EXPECT_TRUE(has_error(d, file, 0, "root.children[1]: region south above north"));
  EXPECT_TRUE(has_error(d, file, 0, "root: geometric error is negative"));
  EXPECT_TRUE(has_error(d, file, 0, "the tileset's geometric error must be a finite number >= 0"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.json"));
  EXPECT_FALSE(std::filesystem::exists(dir / "t.json.part"));
}

TEST(TilesetJson, UnwritablePathIsAnError) {
  TempDir dir;
  semanticmesh::testing::write_text(dir / "file", "x");
  Diagnostics d = write_tileset_json(dir / "file" / "tileset.json", small_tree());
  EXPECT_TRUE(d.has_errors());
  EXPECT_TRUE(
      has_error(d, (dir / "file" / "tileset.json").string(), 0, "cannot write: Not a directory"));
}

}  // namespace
}  // namespace semanticmesh::io
