// Textures cut to what the faces use: the plan's regions cover every face with its
// margin, land disjoint in a smaller image, and each face samples the same colours after.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "gltf_validator.hpp"
#include "semanticmesh/io/glb.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/texture_crop.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using semanticmesh::testing::TempDir;

// Two triangles covering pixels [x0, x1) x [y0, y1) of a w x h image (top row 0).
void add_quad(std::vector<std::array<Vec2, 3>>& faces, double x0, double y0, double x1, double y1,
              int w, int h) {
  auto uv = [&](double x, double y) { return Vec2{x / w, 1 - y / h}; };
  faces.push_back({uv(x0, y0), uv(x1, y0), uv(x1, y1)});
  faces.push_back({uv(x0, y0), uv(x1, y1), uv(x0, y1)});
}

bool disjoint(const CropRegion& a, const CropRegion& b, bool in_new_image) {
  const int ax = in_new_image ? a.to_x : a.x, ay = in_new_image ? a.to_y : a.y;
  const int bx = in_new_image ? b.to_x : b.x, by = in_new_image ? b.to_y : b.y;
  return ax + a.width <= bx || bx + b.width <= ax || ay + a.height <= by || by + b.height <= ay;
}

TEST(TextureCrop, EachUsedRegionWithItsMarginPackedIntoASmallerImage) {
  const int w = 512, h = 256;
  std::vector<std::array<Vec2, 3>> faces;
  add_quad(faces, 40, 30, 80, 70, w, h);      // faces 0, 1
  add_quad(faces, 400, 180, 460, 230, w, h);  // faces 2, 3
  add_quad(faces, 81, 30, 90, 50, w, h);      // 4, 5: touches the first one's margin
  TextureCropOptions o;
  o.margin = 4;
  o.cell = 8;
  const std::optional<CropPlan> plan = plan_texture_crop(faces, w, h, o);
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->regions.size(), 2u);
  ASSERT_EQ(plan->region_of_face.size(), faces.size());
  EXPECT_EQ(plan->region_of_face[0], plan->region_of_face[1]);
  EXPECT_EQ(plan->region_of_face[0], plan->region_of_face[4]);
  EXPECT_EQ(plan->region_of_face[4], plan->region_of_face[5]);
  EXPECT_EQ(plan->region_of_face[2], plan->region_of_face[3]);
  EXPECT_NE(plan->region_of_face[0], plan->region_of_face[2]);
  // Every face's pixels and margin inside its region.
  const double boxes[3][4] = {{40, 30, 80, 70}, {400, 180, 460, 230}, {81, 30, 90, 50}};
  for (int q = 0; q < 3; ++q) {
    const CropRegion& r = plan->regions[plan->region_of_face[2 * q]];
    EXPECT_LE(r.x, boxes[q][0] - o.margin) << q;
    EXPECT_LE(r.y, boxes[q][1] - o.margin) << q;
    EXPECT_GE(r.x + r.width, boxes[q][2] + o.margin) << q;
    EXPECT_GE(r.y + r.height, boxes[q][3] + o.margin) << q;
  }
  // ... and not much more: the cell grid rounds by at most a cell each side.
  const CropRegion& joined = plan->regions[plan->region_of_face[0]];
  const CropRegion& alone = plan->regions[plan->region_of_face[2]];
  EXPECT_LE(joined.width, (90 - 40) + 2 * (o.margin + o.cell));
  EXPECT_LE(alone.width, (460 - 400) + 2 * (o.margin + o.cell));
  EXPECT_LE(alone.height, (230 - 180) + 2 * (o.margin + o.cell));
  for (const CropRegion& r : plan->regions) {
    EXPECT_GE(r.to_x, 0);
    EXPECT_GE(r.to_y, 0);
    EXPECT_LE(r.to_x + r.width, plan->width);
    EXPECT_LE(r.to_y + r.height, plan->height);
    EXPECT_LE(r.x + r.width, w);
    EXPECT_LE(r.y + r.height, h);
  }
  EXPECT_TRUE(disjoint(plan->regions[0], plan->regions[1], true));
  EXPECT_TRUE(disjoint(plan->regions[0], plan->regions[1], false));
  EXPECT_LT(plan->width * plan->height, w * h / 10);
}

TEST(TextureCrop, RegionsWhoseBoxesOverlapAreJoined) {
  const int w = 512, h = 512;
  std::vector<std::array<Vec2, 3>> faces;
  add_quad(faces, 20, 20, 200, 30, w, h);  // an L: its box holds the small square below
  add_quad(faces, 20, 30, 30, 200, w, h);
  add_quad(faces, 100, 100, 120, 120, w, h);
  const std::optional<CropPlan> plan = plan_texture_crop(faces, w, h);
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->regions.size(), 1u);
  for (int r : plan->region_of_face)
    EXPECT_EQ(r, 0);
}

TEST(TextureCrop, NothingToCutWhenRepeatingWholeOrEmpty) {
  const int w = 256, h = 256;
  std::vector<std::array<Vec2, 3>> faces;
  add_quad(faces, 10, 10, 20, 20, w, h);
  EXPECT_TRUE(plan_texture_crop(faces, w, h));
  std::vector<std::array<Vec2, 3>> repeating = faces;
  repeating[1][2] = {1.5, 0.5};
  EXPECT_FALSE(plan_texture_crop(repeating, w, h));
  repeating[1][2] = {std::nan(""), 0.5};
  EXPECT_FALSE(plan_texture_crop(repeating, w, h));
  std::vector<std::array<Vec2, 3>> whole = faces;
  add_quad(whole, 0, 0, 256, 256, w, h);
  EXPECT_FALSE(plan_texture_crop(whole, w, h));
  EXPECT_FALSE(plan_texture_crop({}, w, h));
  // Most of the image used: not worth a second JPEG generation.
  std::vector<std::array<Vec2, 3>> most;
  add_quad(most, 0, 0, 256, 200, w, h);
  EXPECT_FALSE(plan_texture_crop(most, w, h));
}

// 256 x 256 in 32 x 32 blocks of distinct colours: a face sampled at a wrong place, even
// by a few pixels near a block's middle, shows another colour.
ImageRgb blocks() {
  ImageRgb image(256, 256);
  for (int y = 0; y < 256; ++y) {
    for (int x = 0; x < 256; ++x) {
      uint8_t* p = image.at(x, y);
      p[0] = static_cast<uint8_t>(32 * (x / 32) + 16);
      p[1] = static_cast<uint8_t>(32 * (y / 32) + 16);
      p[2] = static_cast<uint8_t>(((x / 32 + y / 32) % 2) ? 220 : 40);
    }
  }
  return image;
}

const uint8_t* sample(const ImageRgb& image, const Vec2& uv) {
  const int x = std::clamp(static_cast<int>(uv[0] * image.width), 0, image.width - 1);
  const int y = std::clamp(static_cast<int>((1 - uv[1]) * image.height), 0, image.height - 1);
  return image.at(x, y);
}

// Quads over blocks (1, 1)-(2, 2) and (6, 5), a third material with a colour only, and
// a face of the textured material without texture coordinates.
MeshSoup textured_soup(const fs::path& texture) {
  MeshSoup s;
  Material facade;
  facade.name = "facade";
  facade.texture = texture.filename().string();
  facade.texture_path = texture;
  Material other = facade;  // a second material on the same atlas
  other.name = "facade_b";
  Material paint;
  paint.name = "paint";
  paint.diffuse = std::array<double, 3>{0.5, 0.5, 0.5};
  s.materials = {facade, other, paint};
  std::vector<std::array<Vec2, 3>> uvs;
  add_quad(uvs, 36, 36, 92, 92, 256, 256);
  add_quad(uvs, 196, 164, 220, 188, 256, 256);
  for (size_t f = 0; f < uvs.size(); ++f) {
    const int32_t v = static_cast<int32_t>(s.positions.size());
    const int32_t t = static_cast<int32_t>(s.texcoords.size());
    for (int k = 0; k < 3; ++k) {
      s.positions.push_back({static_cast<double>(f), static_cast<double>(k), 0});
      s.texcoords.push_back(uvs[f][k]);
    }
    s.add_triangle({v, v + 1, v + 2}, f < 2 ? 0 : 1, kNone, {t, t + 1, t + 2});
  }
  s.positions.push_back({9, 9, 0});
  s.add_triangle({0, 1, 12}, 2);
  s.add_triangle({3, 4, 12}, 0);  // textured material, no coordinates
  return s;
}

TEST(TextureCrop, FacesSampleTheSameColoursInTheCutImage) {
  TempDir dir;
  const ImageRgb original = blocks();
  ASSERT_TRUE(write_jpeg(dir / "atlas.jpg", original, 95).empty());
  const MeshSoup before = textured_soup(dir / "atlas.jpg");
  MeshSoup after = before;
  const Diagnostics d = crop_textures(after);
  EXPECT_TRUE(d.empty());
  ASSERT_TRUE(after.materials[0].texture_bytes);
  EXPECT_EQ(after.materials[0].texture_bytes, after.materials[1].texture_bytes);  // one image
  EXPECT_EQ(after.materials[0].texture, "atlas_crop.jpg");
  EXPECT_EQ(after.materials[0].texture_path, dir / "atlas_crop.jpg");
  EXPECT_FALSE(after.materials[2].texture_bytes);
  const Result<ImageRgb> cut = decode_image(*after.materials[0].texture_bytes, "cut");
  ASSERT_TRUE(cut.ok());
  EXPECT_LT(cut->width * cut->height, 256 * 256 / 4);
  // Untouched: geometry, the untextured faces, the face without coordinates.
  EXPECT_EQ(after.positions, before.positions);
  EXPECT_EQ(after.triangles, before.triangles);
  for (size_t f = 4; f < before.face_count(); ++f)
    EXPECT_EQ(after.triangle_texcoords[f], before.triangle_texcoords[f]) << f;
  // Each textured face's corners pulled a little inwards (a corner itself lies on a block
  // edge), sampled in both: the same block colour.
  for (size_t f = 0; f < 4; ++f) {
    Vec2 mid_before{0, 0}, mid_after{0, 0};
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < 2; ++c) {
        mid_before[c] += before.texcoords[before.triangle_texcoords[f][k]][c] / 3;
        mid_after[c] += after.texcoords[after.triangle_texcoords[f][k]][c] / 3;
      }
    }
    for (int k = 0; k < 3; ++k) {
      Vec2 a, b;
      for (int c = 0; c < 2; ++c) {
        a[c] = 0.8 * before.texcoords[before.triangle_texcoords[f][k]][c] + 0.2 * mid_before[c];
        b[c] = 0.8 * after.texcoords[after.triangle_texcoords[f][k]][c] + 0.2 * mid_after[c];
      }
      const uint8_t* p = sample(original, a);
      const uint8_t* q = sample(*cut, b);
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(q[c], p[c], 8) << f << " corner " << k;
    }
  }
}

TEST(TextureCrop, RepeatingTexturesAndUnreadableFilesStayAsTheyAre) {
  TempDir dir;
  ASSERT_TRUE(write_jpeg(dir / "atlas.jpg", blocks(), 95).empty());
  MeshSoup repeating = textured_soup(dir / "atlas.jpg");
  repeating.texcoords[0] = {2.0, 0.5};
  const MeshSoup kept = repeating;
  EXPECT_TRUE(crop_textures(repeating).empty());
  EXPECT_EQ(repeating, kept);
  MeshSoup missing = textured_soup(dir / "gone.jpg");
  const MeshSoup as_given = missing;
  crop_textures(missing);
  EXPECT_EQ(missing, as_given);
}

TEST(TextureCrop, GlbWithCutTexturesIsSmallerAndValid) {
  TempDir dir;
  // Noise, as photographs are, so the bytes follow the pixels.
  ImageRgb noisy(512, 512);
  uint32_t state = 12345;
  for (uint8_t& v : noisy.pixels) {
    state = state * 1664525u + 1013904223u;
    v = static_cast<uint8_t>(state >> 24);
  }
  ASSERT_TRUE(write_jpeg(dir / "atlas.jpg", noisy, 90).empty());
  const MeshSoup soup = textured_soup(dir / "atlas.jpg");
  GlbOptions o;
  o.building_id = "B1";
  ASSERT_FALSE(write_glb(soup, dir / "whole.glb", o).has_errors());
  o.crop_textures = true;
  ASSERT_FALSE(write_glb(soup, dir / "cut.glb", o).has_errors());
  EXPECT_TRUE(passes_gltf_validator(dir / "cut.glb"));
  EXPECT_LT(fs::file_size(dir / "cut.glb"), fs::file_size(dir / "whole.glb") / 4);
  const Result<GlbContent> back = read_glb(dir / "cut.glb");
  ASSERT_TRUE(back.ok());
  bool textured = false;
  for (const Material& m : back->soup.materials) {
    if (!m.texture_bytes) continue;
    textured = true;
    const auto size = image_dimensions(*m.texture_bytes);
    ASSERT_TRUE(size);
    EXPECT_LT((*size)[0] * (*size)[1], 512 * 512 / 4);
  }
  EXPECT_TRUE(textured);
}

// Three materials with their own images (solid colours, sizes apart), one repeating, one
// with a colour only: the three drawn from one atlas by one material after, the rest kept.
TEST(TexturePack, ManyImagesBecomeOneAtlasAndOneMaterial) {
  MeshSoup s;
  const int sizes[3][2] = {{64, 32}, {32, 32}, {16, 48}};
  const uint8_t colours[4][3] = {{200, 30, 30}, {30, 200, 30}, {30, 30, 200}, {90, 90, 90}};
  for (int m = 0; m < 4; ++m) {
    ImageRgb image(m < 3 ? sizes[m][0] : 8, m < 3 ? sizes[m][1] : 8);
    for (size_t i = 0; i < image.pixels.size(); ++i)
      image.pixels[i] = colours[m][i % 3];
    Result<std::string> jpeg = encode_jpeg(image, "image", 95);
    ASSERT_TRUE(jpeg.ok());
    Material mat;
    mat.name = "m" + std::to_string(m);
    mat.texture = mat.name + ".jpg";
    mat.texture_bytes = std::make_shared<const std::string>(*jpeg);
    s.materials.push_back(mat);
  }
  Material paint;
  paint.name = "paint";
  paint.diffuse = std::array<double, 3>{0.5, 0.5, 0.5};
  s.materials.push_back(paint);
  for (int f = 0; f < 5; ++f) {
    const int32_t v = static_cast<int32_t>(s.positions.size());
    const int32_t t = static_cast<int32_t>(s.texcoords.size());
    s.positions.insert(s.positions.end(), {{1.0 * f, 0, 0}, {f + 1.0, 0, 0}, {1.0 * f, 1, 0}});
    s.texcoords.insert(s.texcoords.end(), {{0.1, 0.1}, {0.9, 0.1}, {0.1, f == 3 ? 3.0 : 0.9}});
    s.add_triangle({v, v + 1, v + 2}, f, kNone, {t, t + 1, t + 2});
  }
  const MeshSoup before = s;
  Diagnostics d;
  EXPECT_EQ(pack_textures(s, {}, d), 3u);
  EXPECT_TRUE(d.empty());
  ASSERT_EQ(s.materials.size(), before.materials.size() + 1);
  const int32_t atlas = static_cast<int32_t>(before.materials.size());
  EXPECT_EQ(s.face_material[0], atlas);
  EXPECT_EQ(s.face_material[1], atlas);
  EXPECT_EQ(s.face_material[2], atlas);
  EXPECT_EQ(s.face_material[3], 3);  // repeats: its own image
  EXPECT_EQ(s.face_material[4], 4);
  EXPECT_EQ(s.triangle_texcoords[3], before.triangle_texcoords[3]);
  const Result<ImageRgb> image = decode_image(*s.materials[atlas].texture_bytes, "atlas");
  ASSERT_TRUE(image.ok());
  EXPECT_LE(image->width * image->height, 2 * (64 * 32 + 32 * 32 + 16 * 48) + 2000);
  for (int f = 0; f < 3; ++f) {
    Vec2 mid{0, 0};
    for (int32_t t : s.triangle_texcoords[f])
      for (int c = 0; c < 2; ++c)
        mid[c] += s.texcoords[t][c] / 3;
    const uint8_t* p = sample(*image, mid);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(p[c], colours[f][c], 12) << f;
  }
}

}  // namespace
}  // namespace semanticmesh::io
