// 3D Tiles input, on tile sets third-party tools wrote (gltfpack, gltf-pipeline,
// 3d-tiles-tools; tests/support/make_3dtiles_tileset.sh) from a synthetic ContextCapture
// district: every tile read back, taken from ECEF to the district's UTM frame, holds the
// faces of its OBJ. Broken files are tool-written ones cut or changed.

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <webp/encode.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <random>

#include "face_match.hpp"
#include "gltf_validator.hpp"  // shell_quote
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/tiles3d.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "test_support.hpp"

#ifndef SEMANTICMESH_TILES3D_FIXTURE
#error "SEMANTICMESH_TILES3D_FIXTURE must name the tiles3d_fixture program (from CMake)"
#endif

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using semanticmesh::testing::has_error;
using semanticmesh::testing::has_warning;
using semanticmesh::testing::read_text;
using semanticmesh::testing::same_faces;
using semanticmesh::testing::TempDir;
using semanticmesh::testing::write_text;

// The district's tile set (4 buildings, EPSG:32650) and its 3D Tiles variants, made once
// per ctest run.
fs::path district() {
  return semanticmesh::testing::shared_district("tiles3d_district", {"--buildings", "4"}) / "tiles";
}

const fs::path& fixtures() {
  return semanticmesh::testing::shared_output("tiles3d_fixtures", [](const fs::path& dir) {
    const fs::path source(SEMANTICMESH_SOURCE_DIR);
    const fs::path bin = source / "tools" / "node_modules" / ".bin";
    if (!fs::exists(bin / "gltfpack") || !fs::exists(bin / "3d-tiles-tools")) {
      ADD_FAILURE() << "gltfpack / gltf-pipeline / 3d-tiles-tools are not installed in "
                    << bin.string() << ": run scripts/setup";
      return false;
    }
    const auto r = semanticmesh::testing::run_shell(
        shell_quote((source / "tests" / "support" / "make_3dtiles_tileset.sh").string()) + " " +
        shell_quote(district().string()) + " " + shell_quote(dir.string()) + " " +
        shell_quote(SEMANTICMESH_TILES3D_FIXTURE) + " " + shell_quote(bin.string()));
    if (r.exit_code != 0) ADD_FAILURE() << "make_3dtiles_tileset.sh: " << r.err << r.out;
    return r.exit_code == 0;
  });
}

// The district's frame and each tile's OBJ, by tile name.
struct Originals {
  LocalFrame frame;
  std::map<std::string, MeshSoup> tiles;
};
const Originals& originals() {
  static const Originals o = [] {
    Originals read;
    auto layout = read_tileset_layout(district());
    EXPECT_TRUE(layout.ok());
    if (!layout) return read;
    read.frame = layout->frame;
    for (const TileFiles& t : layout->tiles) {
      if (t.files.empty()) continue;
      auto soup = read_obj(t.files.front());
      EXPECT_TRUE(soup.ok()) << t.files.front();
      if (soup) read.tiles.emplace(t.name, std::move(*soup));
    }
    return read;
  }();
  return o;
}

// ECEF -> the district's frame (UTM minus its origin), through tiling's CrsTransform.
MeshSoup to_district_frame(MeshSoup soup) {
  Crs ecef;
  ecef.epsg = 4978;
  auto t = tiling::CrsTransform::create(ecef, originals().frame.crs);
  EXPECT_TRUE(t.ok());
  if (!t) return soup;
  for (Vec3& p : soup.positions) {
    auto q = t->apply(p);
    EXPECT_TRUE(q.ok());
    if (!q) continue;
    for (int k = 0; k < 3; ++k)
      p[k] = (*q)[k] - originals().frame.origin[k];
  }
  return soup;
}

double extent(const MeshSoup& s) {
  const Bounds b = bounds(s);
  return std::max({b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]});
}

struct Variant {
  const char* name;
  const char* tileset;
  int position_bits;  // 0: float (within 1 mm)
  int texcoord_bits;  // 0: float (within 1e-4)
  // The bits are of a grid over the mesh's extent (KHR_mesh_quantization), or with
  // `exponential` of each value's mantissa (meshopt's EXPONENTIAL filter).
  bool exponential = false;
};

class Tiles3dVariant : public ::testing::TestWithParam<Variant> {};

// (a) Each tile read back, in UTM, is its OBJ; (b) its texture is the OBJ's JPEG.
TEST_P(Tiles3dVariant, TilesReadBackAsTheirObj) {
  const Variant& v = GetParam();
  ASSERT_FALSE(fixtures().empty());
  auto tree = read_tiles3d_tree(fixtures() / v.name / v.tileset);
  ASSERT_TRUE(tree.ok()) << format(tree.diagnostics.items().front());
  ASSERT_EQ(tree->contents.size(), originals().tiles.size());
  size_t faces = 0;
  double seconds = 0;
  for (const Tiles3dContent& c : tree->contents) {
    const auto start = std::chrono::steady_clock::now();
    auto soup = read_tiles3d_content(c);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(soup.ok()) << format(soup.diagnostics.items().front());
    EXPECT_TRUE(soup.diagnostics.empty()) << format(soup.diagnostics.items().front());
    EXPECT_EQ(check_invariants(*soup), "");
    const MeshSoup& obj = originals().tiles.at(c.path.stem().string());
    faces += soup->face_count();
    // Quantized: a step of the grid gltfpack spreads over the mesh's extent (half a step
    // either side). Exponential: one unit in the last place of a signed mantissa, for
    // values up to twice the extent (the ENU origin is the district's centre) and up to 1.
    double dp = 1e-3, duv = 1e-4;
    if (v.exponential) {
      dp = 2 * extent(obj) / (1 << (v.position_bits - 1));
      duv = 1.0 / (1 << (v.texcoord_bits - 1));
    } else if (v.position_bits) {
      dp = extent(obj) / ((1 << v.position_bits) - 1);
      duv = 1.0 / ((1 << v.texcoord_bits) - 1);
    }
    EXPECT_TRUE(same_faces(obj, to_district_frame(*soup), dp, duv)) << c.path;
    ASSERT_EQ(soup->materials.size(), 1u);
    const Material& m = soup->materials[0];
    ASSERT_TRUE(m.texture_bytes) << c.path;
    EXPECT_EQ(m.texture, c.path.stem().string() + "_img0.jpg");
    EXPECT_EQ(m.texture_path, c.path.parent_path() / m.texture);
    ASSERT_EQ(obj.materials.size(), 1u);
    EXPECT_EQ(*m.texture_bytes, read_text(obj.materials[0].texture_path));
  }
  std::printf("%s: %zu faces in %.3f s, %.0f faces/s\n", v.name, faces, seconds,
              faces / std::max(seconds, 1e-9));
}

std::string variant_name(const ::testing::TestParamInfo<Variant>& p) {
  return std::string(p.param.name) +
         (std::string(p.param.tileset) == "tileset.json" ? "" : "_tool");
}

INSTANTIATE_TEST_SUITE_P(Tools, Tiles3dVariant,
                         ::testing::Values(Variant{"plain", "tileset.json", 0, 0},
                                           Variant{"meshopt", "tileset.json", 0, 0},
                                           Variant{"exponential", "tileset.json", 16, 12, true},
                                           Variant{"quantized", "tileset.json", 14, 12},
                                           Variant{"draco", "tileset.json", 0, 0},
                                           Variant{"b3dm", "tileset.json", 0, 0},
                                           Variant{"b3dm", "tileset_tool.json", 0, 0}),
                         variant_name);

TEST(Tiles3d, SameFileSameSoup) {
  ASSERT_FALSE(fixtures().empty());
  for (const char* v : {"quantized", "draco", "b3dm"}) {
    auto tree = read_tiles3d_tree(fixtures() / v);
    ASSERT_TRUE(tree.ok());
    auto a = read_tiles3d_content(tree->contents.front());
    auto b = read_tiles3d_content(tree->contents.front());
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(*a == *b) << v;
  }
}

TEST(Tiles3d, TreeDescribesTheTileset) {
  ASSERT_FALSE(fixtures().empty());
  auto tree = read_tiles3d_tree(fixtures() / "b3dm");
  ASSERT_TRUE(tree.ok());
  EXPECT_EQ(tree->version, "1.0");
  EXPECT_EQ(tree->tileset_json, fixtures() / "b3dm" / "tileset.json");
  EXPECT_EQ(tree->tiles, originals().tiles.size() + 1);
  EXPECT_EQ(tree->max_depth, 1);
  EXPECT_EQ(tree->geometric_errors, std::vector<double>{0.0});
  EXPECT_EQ(tree->root_volume.kind, Tiles3dVolume::Kind::Box);
  const Tiles3dContent& c = tree->contents.at(1);
  EXPECT_EQ(c.tile_path, "root.children[1]");
  EXPECT_EQ(c.depth, 1);
  EXPECT_EQ(c.uri, c.path.filename().string());
  EXPECT_EQ(c.transform, tree->root_volume.transform);
  EXPECT_NE(c.transform, kTiles3dIdentity);
}

// (c) Which contents a geometric error chooses, REPLACE and ADD, on a coarse parent
// (gltfpack -si) over its fine child.
std::vector<std::string> chosen(const fs::path& tileset, std::optional<double> error) {
  Tiles3dReadOptions options;
  options.geometric_error = error;
  auto tree = read_tiles3d_tree(tileset, options);
  EXPECT_TRUE(tree.ok());
  std::vector<std::string> uris;
  if (tree) {
    for (const Tiles3dContent& c : tree->contents)
      uris.push_back(c.uri);
  }
  return uris;
}

Tiles3dContent chosen_content(const fs::path& tileset, std::optional<double> error) {
  Tiles3dReadOptions options;
  options.geometric_error = error;
  auto tree = read_tiles3d_tree(tileset, options);
  EXPECT_TRUE(tree.ok() && !tree->contents.empty());
  return tree && !tree->contents.empty() ? tree->contents.front() : Tiles3dContent{};
}

TEST(Tiles3d, GeometricErrorChoosesTheCut) {
  ASSERT_FALSE(fixtures().empty());
  const fs::path replace = fixtures() / "lod" / "tileset.json";
  const fs::path add = fixtures() / "lod" / "tileset_add.json";
  using V = std::vector<std::string>;
  EXPECT_EQ(chosen(replace, std::nullopt), V{"fine.glb"});
  EXPECT_EQ(chosen(replace, 8.0), V{"coarse.glb"});
  EXPECT_EQ(chosen(replace, 100.0), V{"coarse.glb"});
  EXPECT_EQ(chosen(replace, 7.9), V{"fine.glb"});
  EXPECT_EQ(chosen(add, std::nullopt), (V{"coarse.glb", "fine.glb"}));
  EXPECT_EQ(chosen(add, 8.0), V{"coarse.glb"});
  EXPECT_EQ(chosen(add, 0.0), (V{"coarse.glb", "fine.glb"}));
  auto tree = read_tiles3d_tree(replace);
  ASSERT_TRUE(tree.ok());
  EXPECT_EQ(tree->geometric_errors, (std::vector<double>{8.0, 0.0}));
  auto coarse = read_tiles3d_content(chosen_content(replace, 8.0));
  auto fine = read_tiles3d_content(chosen_content(replace, std::nullopt));
  ASSERT_TRUE(coarse.ok() && fine.ok());
  EXPECT_LT(coarse->face_count(), fine->face_count());
}

// An external tile set is followed with its tile's transform; one that refers back is
// refused.
TEST(Tiles3d, ExternalTilesetsAreFollowed) {
  ASSERT_FALSE(fixtures().empty());
  TempDir dir;
  fs::copy(fixtures() / "plain", dir / "plain");
  write_text(dir / "tileset.json", R"({"asset": {"version": "1.1"}, "geometricError": 100,
    "root": {"boundingVolume": {"sphere": [0, 0, 0, 1e7]}, "geometricError": 100,
             "children": [{"boundingVolume": {"sphere": [0, 0, 0, 1e7]}, "geometricError": 60,
                           "content": {"uri": "plain/tileset.json"}}]}})");
  auto tree = read_tiles3d_tree(dir.path());
  ASSERT_TRUE(tree.ok()) << format(tree.diagnostics.items().front());
  auto direct = read_tiles3d_tree(dir / "plain");
  ASSERT_TRUE(direct.ok());
  ASSERT_EQ(tree->contents.size(), direct->contents.size());
  EXPECT_EQ(tree->contents[0].path, direct->contents[0].path);
  EXPECT_EQ(tree->contents[0].transform, direct->contents[0].transform);
  EXPECT_EQ(tree->contents[0].tile_path, "root.children[0] > plain/tileset.json root.children[0]");
  EXPECT_EQ(tree->contents[0].depth, 3);

  // plain/tileset.json now refers back to the outer one.
  std::string outer = read_text(dir / "tileset.json");
  outer.replace(outer.find("plain/tileset.json"), 18, "../tileset.json");
  write_text(dir / "plain" / "tileset.json", outer);
  auto cycle = read_tiles3d_tree(dir.path());
  EXPECT_FALSE(cycle.ok());
  EXPECT_TRUE(has_error(cycle.diagnostics, (dir / "tileset.json").string(), 0, "in a cycle"));
}

bool keep_no_pixels(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                    const unsigned char*, int, void*) {
  return true;
}

// A plain tile as tinygltf (a writer too) holds it, images left in their bufferViews.
tinygltf::Model plain_tile(const std::string& name) {
  tinygltf::Model model;
  tinygltf::TinyGLTF gltf;
  gltf.SetImageLoader(keep_no_pixels, nullptr);
  std::string err, warn;
  EXPECT_TRUE(gltf.LoadBinaryFromFile(&model, &err, &warn,
                                      (fixtures() / "plain" / (name + ".glb")).string()))
      << err;
  return model;
}

void write_glb(tinygltf::Model& model, const fs::path& file) {
  tinygltf::TinyGLTF gltf;
  EXPECT_TRUE(gltf.WriteGltfSceneToFile(&model, file.string(), true, true, false, true));
}

// The tile's texture re-encoded as lossless WebP (libwebp) behind EXT_texture_webp, the
// GLB written by tinygltf: no tool we have writes WebP textures (gltfpack's node build
// has no encoder). Read back as a PNG of the same pixels.
TEST(Tiles3d, WebpTexturesBecomePngOfTheSamePixels) {
  ASSERT_FALSE(fixtures().empty());
  const auto& [name, obj] = *originals().tiles.begin();
  auto jpeg = read_image(obj.materials.at(0).texture_path);
  ASSERT_TRUE(jpeg.ok());
  uint8_t* webp = nullptr;
  const size_t webp_size =
      WebPEncodeLosslessRGB(jpeg->pixels.data(), jpeg->width, jpeg->height, jpeg->width * 3, &webp);
  ASSERT_GT(webp_size, 0u);
  tinygltf::Model model = plain_tile(name);
  std::vector<unsigned char>& data = model.buffers.at(0).data;
  data.resize((data.size() + 3) & ~size_t{3});
  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = data.size();
  view.byteLength = webp_size;
  data.insert(data.end(), webp, webp + webp_size);
  WebPFree(webp);
  model.bufferViews.push_back(view);
  tinygltf::Image image;
  image.bufferView = static_cast<int>(model.bufferViews.size() - 1);
  image.mimeType = "image/webp";
  model.images.push_back(image);
  tinygltf::Value::Object source{{"source", tinygltf::Value(int(model.images.size() - 1))}};
  model.textures.at(0).extensions["EXT_texture_webp"] = tinygltf::Value(source);
  model.extensionsUsed.push_back("EXT_texture_webp");
  TempDir dir;
  const fs::path file = dir / (name + ".glb");
  write_glb(model, file);
  Tiles3dContent c;
  c.path = file;
  auto soup = read_tiles3d_content(c);
  ASSERT_TRUE(soup.ok()) << format(soup.diagnostics.items().front());
  const Material& m = soup->materials.at(0);
  ASSERT_TRUE(m.texture_bytes);
  EXPECT_EQ(m.texture, name + "_img" + std::to_string(model.images.size() - 1) + ".png");
  write_text(dir / "back.png", *m.texture_bytes);
  auto png = read_image(dir / "back.png");
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png->width, jpeg->width);
  EXPECT_EQ(png->height, jpeg->height);
  EXPECT_TRUE(png->pixels == jpeg->pixels);
  auto again = read_tiles3d_content(c);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again->materials.at(0).texture_bytes, *m.texture_bytes);  // deterministic
}

// A texture only KHR_texture_basisu (KTX2) shows loses its image with a warning; the
// geometry stays.
TEST(Tiles3d, Ktx2TexturesAreDroppedWithAWarning) {
  ASSERT_FALSE(fixtures().empty());
  const auto& [name, obj] = *originals().tiles.begin();
  tinygltf::Model model = plain_tile(name);
  tinygltf::Texture& texture = model.textures.at(0);
  texture.extensions["KHR_texture_basisu"] =
      tinygltf::Value(tinygltf::Value::Object{{"source", tinygltf::Value(texture.source)}});
  texture.source = -1;
  model.extensionsUsed.push_back("KHR_texture_basisu");
  model.extensionsRequired.push_back("KHR_texture_basisu");
  TempDir dir;
  const fs::path file = dir / "ktx2.glb";
  write_glb(model, file);
  Tiles3dContent c;
  c.path = file;
  auto soup = read_tiles3d_content(c);
  ASSERT_TRUE(soup.ok());
  EXPECT_TRUE(has_warning(soup.diagnostics, file.string(), 0,
                          "texture 0 is KTX2 (KHR_texture_basisu), which is not supported"));
  EXPECT_EQ(soup.diagnostics.worst_loss(), Lost::Appearance);
  EXPECT_EQ(soup->face_count(), obj.face_count());
  EXPECT_FALSE(soup->materials.at(0).texture_bytes);
  EXPECT_TRUE(soup->materials.at(0).texture.empty());
}

// (d) Broken files: each a clear error naming the file, nothing read.
class Tiles3dBad : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_FALSE(fixtures().empty()); }
  fs::path copy_of(const std::string& variant, const std::string& file) {
    const fs::path to = dir_ / file;
    fs::copy_file(fixtures() / variant / file, to);
    return to;
  }
  Result<MeshSoup> read(const fs::path& file) {
    Tiles3dContent c;
    c.path = file;
    return read_tiles3d_content(c);
  }
  std::string first_tile() { return originals().tiles.begin()->first; }
  TempDir dir_;
};

TEST_F(Tiles3dBad, TruncatedB3dm) {
  const fs::path f = copy_of("b3dm", first_tile() + ".b3dm");
  const auto size = fs::file_size(f);
  fs::resize_file(f, size / 2);
  auto r = read(f);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics, f.string(), 0,
                        "b3dm header says " + std::to_string(size) + " bytes but the file has " +
                            std::to_string(size / 2) + " (truncated"));
  fs::resize_file(f, 20);
  EXPECT_TRUE(has_error(read(f).diagnostics, f.string(), 0, "shorter than its 28-byte header"));
}

TEST_F(Tiles3dBad, B3dmLengthsDisagreeWithItsSize) {
  const fs::path f = copy_of("b3dm", first_tile() + ".b3dm");
  std::string bytes = read_text(f);
  bytes += std::string(8, ' ');
  write_text(f, bytes);
  EXPECT_TRUE(has_error(read(f).diagnostics, f.string(), 0, "bytes but the file has"));
  bytes.resize(bytes.size() - 8);
  // The feature table's JSON length (bytes 12..15) past the end of the file.
  const uint32_t huge = 0x7fffffff;
  std::memcpy(bytes.data() + 12, &huge, 4);
  write_text(f, bytes);
  EXPECT_TRUE(has_error(read(f).diagnostics, f.string(), 0, "run past the file's"));
}

TEST_F(Tiles3dBad, TruncatedGlb) {
  const fs::path f = copy_of("meshopt", first_tile() + ".glb");
  fs::resize_file(f, fs::file_size(f) - 100);
  EXPECT_TRUE(has_error(read(f).diagnostics, f.string(), 0, "truncated glTF"));
}

TEST_F(Tiles3dBad, RandomBytes) {
  std::mt19937 random(23);
  std::string bytes(4096, '\0');
  for (char& c : bytes)
    c = static_cast<char>(random());
  write_text(dir_ / "random.glb", bytes);
  EXPECT_TRUE(has_error(read(dir_ / "random.glb").diagnostics, (dir_ / "random.glb").string(), 0,
                        "neither b3dm nor binary glTF"));
  // The same after a real GLB's magic: its lengths are nonsense.
  bytes.replace(0, 4, "glTF");
  write_text(dir_ / "random.glb", bytes);
  EXPECT_FALSE(read(dir_ / "random.glb").ok());
}

TEST_F(Tiles3dBad, UnknownRequiredExtension) {
  // tinygltf (a writer too) adds the requirement to a tool-written tile.
  tinygltf::Model model = plain_tile(first_tile());
  model.extensionsRequired.push_back("EXT_made_up");
  model.extensionsUsed.push_back("EXT_made_up");
  const fs::path f = dir_ / "required.glb";
  write_glb(model, f);
  auto r = read(f);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics, f.string(), 0, "requires the extension EXT_made_up"));
}

TEST_F(Tiles3dBad, MissingContentFile) {
  const fs::path t = copy_of("plain", "tileset.json");
  auto r = read_tiles3d_tree(t);
  ASSERT_TRUE(r.ok());  // the tile's loss, not the set's
  ASSERT_FALSE(r->contents.empty());
  EXPECT_EQ(r->contents[0].uri, first_tile() + ".glb");
  EXPECT_TRUE(has_error(read_tiles3d_content(r->contents[0]).diagnostics,
                        r->contents[0].path.string(), 0, "cannot open"));
}

TEST_F(Tiles3dBad, TilesetJsonSyntaxError) {
  write_text(dir_ / "tileset.json",
             "{\n  \"asset\": {\"version\": \"1.0\"},\n  \"root\": {,}\n}\n");
  auto r = read_tiles3d_tree(dir_.path());
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics, (dir_ / "tileset.json").string(), 3, "JSON syntax error"));
  EXPECT_TRUE(has_error(read_tiles3d_tree(dir_ / "none.json").diagnostics,
                        (dir_ / "none.json").string(), 0, "cannot open"));
}

TEST_F(Tiles3dBad, ImplicitTilingIsNotSupported) {
  write_text(dir_ / "tileset.json", R"({"asset": {"version": "1.1"}, "geometricError": 1,
    "root": {"boundingVolume": {"box": [0,0,0, 1,0,0, 0,1,0, 0,0,1]}, "geometricError": 1,
             "content": {"uri": "content/{level}/{x}/{y}.glb"},
             "implicitTiling": {"subdivisionScheme": "QUADTREE", "subtreeLevels": 2,
                                "availableLevels": 2, "subtrees": {"uri": "s/{level}.subtree"}}}})");
  auto r = read_tiles3d_tree(dir_.path());
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics, (dir_ / "tileset.json").string(), 0,
                        "root: implicit tiling is not supported"));
}

TEST_F(Tiles3dBad, TileWithoutGeometricError) {
  write_text(dir_ / "tileset.json", R"({"asset": {"version": "1.0"}, "geometricError": 1,
    "root": {"boundingVolume": {"box": [0,0,0, 1,0,0, 0,1,0, 0,0,1]}, "geometricError": 1,
             "children": [{"boundingVolume": {"region": [0, 0, 1]}, "geometricError": 0}]}})");
  auto r = read_tiles3d_tree(dir_.path());
  EXPECT_TRUE(has_error(r.diagnostics, (dir_ / "tileset.json").string(), 0,
                        "root.children[0]: boundingVolume.region must be 6 numbers"));
}

}  // namespace
}  // namespace semanticmesh::io
