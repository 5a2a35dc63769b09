#include <gtest/gtest.h>
#include <stb/stb_image_write.h>  // the implementation is in semanticmesh_io (stb_impl.cpp)

#include <cstdlib>

#include "io_test_helpers.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using testing::each_is;
using testing::has_error;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

constexpr uint8_t kLeft[3] = {200, 30, 40};
constexpr uint8_t kRight[3] = {20, 120, 220};

// 64 x 32, left half one colour, right half another.
ImageRgb two_colour() {
  ImageRgb image(64, 32);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      const uint8_t* c = x < 32 ? kLeft : kRight;
      std::copy(c, c + 3, image.at(x, y));
    }
  }
  return image;
}

TEST(Jpeg, WritesAndReadsBackWithinJpegTolerance) {
  TempDir dir;
  const ImageRgb image = two_colour();
  ASSERT_TRUE(write_jpeg(dir / "t.jpg", image).empty());
  EXPECT_FALSE(fs::exists(dir / "t.jpg.part"));
  EXPECT_EQ(read_text(dir / "t.jpg").substr(0, 2), "\xFF\xD8");
  const Result<ImageRgb> back = read_image(dir / "t.jpg");
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back.diagnostics.empty());
  ASSERT_EQ(back->width, 64);
  ASSERT_EQ(back->height, 32);
  ASSERT_EQ(back->pixels.size(), 64u * 32 * 3);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      if (std::abs(x - 32) < 8) continue;  // ringing at the colour edge
      const uint8_t* want = x < 32 ? kLeft : kRight;
      for (int k = 0; k < 3; ++k)
        ASSERT_NEAR(back->at(x, y)[k], want[k], 8) << "x " << x << " y " << y << " channel " << k;
    }
  }
}

TEST(Jpeg, OutputIsDeterministic) {
  TempDir dir;
  ASSERT_TRUE(write_jpeg(dir / "a.jpg", two_colour(), 75).empty());
  ASSERT_TRUE(write_jpeg(dir / "b.jpg", two_colour(), 75).empty());
  EXPECT_EQ(read_text(dir / "a.jpg"), read_text(dir / "b.jpg"));
  ASSERT_TRUE(write_jpeg(dir / "c.jpg", two_colour(), 95).empty());
  EXPECT_NE(read_text(dir / "a.jpg"), read_text(dir / "c.jpg"));
}

TEST(Jpeg, ReadsPngExactlyAndDropsAlpha) {
  TempDir dir;
  const uint8_t rgba[2 * 2 * 4] = {1, 2, 3, 255, 4, 5, 6, 0, 7, 8, 9, 128, 250, 251, 252, 1};
  ASSERT_TRUE(stbi_write_png((dir / "t.png").c_str(), 2, 2, 4, rgba, 2 * 4));
  const Result<ImageRgb> r = read_image(dir / "t.png");
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->width, 2);
  EXPECT_EQ(r->height, 2);
  EXPECT_EQ(r->pixels, (std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9, 250, 251, 252}));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{"alpha channel dropped: textures are read as RGB"});
  EXPECT_FALSE(r.diagnostics.has_errors());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Warning, (dir / "t.png").string(), 0));
}

TEST(Jpeg, WriteErrorsLeaveNothing) {
  TempDir dir;
  const std::string file = (dir / "t.jpg").string();
  const Diagnostics empty = write_jpeg(dir / "t.jpg", ImageRgb{});
  EXPECT_TRUE(each_is(empty, Severity::Error, file, 0));
  EXPECT_EQ(messages(empty),
            std::vector<std::string>{"cannot write an empty image (0 x 0); nothing was written"});
  ImageRgb short_buffer = two_colour();
  short_buffer.pixels.pop_back();
  const Diagnostics too_short = write_jpeg(dir / "t.jpg", short_buffer);
  EXPECT_TRUE(each_is(too_short, Severity::Error, file, 0));
  EXPECT_EQ(messages(too_short),
            std::vector<std::string>{
                "image buffer has 6143 bytes, expected 64 x 32 x 3; nothing was written"});
  const Diagnostics quality = write_jpeg(dir / "t.jpg", two_colour(), 0);
  EXPECT_TRUE(each_is(quality, Severity::Error, file, 0));
  EXPECT_EQ(messages(quality),
            std::vector<std::string>{"JPEG quality 0 is outside 1..100; nothing was written"});
  const Diagnostics no_folder = write_jpeg(dir / "none" / "t.jpg", two_colour());
  EXPECT_EQ(no_folder.error_count(), 1u);
  EXPECT_TRUE(has_error(no_folder, (dir / "none" / "t.jpg").string(), 0,
                        "cannot write: No such file or directory"));
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(Jpeg, ReadErrors) {
  TempDir dir;
  Result<ImageRgb> r = read_image(dir / "none.jpg");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().at(0).file, (dir / "none.jpg").string());
  EXPECT_TRUE(has_error(r.diagnostics, (dir / "none.jpg").string(), 0,
                        "cannot open: No such file or directory"));

  write_text(dir / "t.bmp", "BM not really a bitmap");
  r = read_image(dir / "t.bmp");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, (dir / "t.bmp").string(), 0));
  EXPECT_EQ(messages(r.diagnostics),
            std::vector<std::string>{"not a JPEG or PNG file (textures must be one of the two)"});

  ASSERT_TRUE(write_jpeg(dir / "t.jpg", two_colour()).empty());
  write_text(dir / "cut.jpg", read_text(dir / "t.jpg").substr(0, 100));
  r = read_image(dir / "cut.jpg");
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, (dir / "cut.jpg").string(), 0));
  EXPECT_EQ(
      messages(r.diagnostics),
      std::vector<std::string>{"truncated or corrupt JPEG file: it cannot be decoded (write it "
                               "again from the source image)"});
  const std::string jpg = read_text(dir / "t.jpg");
  write_text(dir / "half.jpg", jpg.substr(0, jpg.size() / 2));
  r = read_image(dir / "half.jpg");
  EXPECT_TRUE(each_is(r.diagnostics, Severity::Error, (dir / "half.jpg").string(), 0));
  EXPECT_EQ(
      messages(r.diagnostics),
      std::vector<std::string>{"truncated or corrupt JPEG file: it cannot be decoded (write it "
                               "again from the source image)"});
}

// The cheap check a tile's textures get: a whole file passes, a cut one does not.
TEST(Image, ProblemIsFoundWithoutDecoding) {
  TempDir dir;
  ASSERT_TRUE(write_jpeg(dir / "t.jpg", two_colour()).empty());
  EXPECT_EQ(image_problem(dir / "t.jpg"), "");
  const std::string jpg = read_text(dir / "t.jpg");
  write_text(dir / "half.jpg", jpg.substr(0, jpg.size() / 2));
  EXPECT_EQ(image_problem(dir / "half.jpg"),
            "its JPEG end marker is missing: the file was cut short");
  write_text(dir / "head.jpg", jpg.substr(0, 20));
  EXPECT_EQ(image_problem(dir / "head.jpg"), "its JPEG header cannot be read (corrupt)");
  write_text(dir / "t.bmp", "BM not an image");
  EXPECT_EQ(image_problem(dir / "t.bmp"),
            "not a JPEG or PNG file (textures must be one of the two)");
  EXPECT_EQ(image_problem(dir / "none.jpg"), "cannot open: No such file or directory");
}

// The same check for an image a tile file embeds.
TEST(Image, ProblemOfBytesInMemory) {
  TempDir dir;
  ASSERT_TRUE(write_jpeg(dir / "t.jpg", two_colour()).empty());
  const std::string jpg = read_text(dir / "t.jpg");
  EXPECT_EQ(image_bytes_problem(jpg), "");
  EXPECT_EQ(image_bytes_problem(jpg.substr(0, jpg.size() / 2)),
            "its JPEG end marker is missing: the file was cut short");
  EXPECT_EQ(image_bytes_problem("GIF89a"),
            "not a JPEG or PNG file (textures must be one of the two)");
}

TEST(ResizeImage, DownscalesInLinearLightKeepingWhatIsWhere) {
  ImageRgb image(64, 32);
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 64; ++x) {
      uint8_t* p = image.at(x, y);
      // Left: a fine black-and-white checkerboard; right: pure blue.
      const bool white = x < 32 && (x + y) % 2 == 0;
      p[0] = x < 32 ? (white ? 255 : 0) : 0;
      p[1] = p[0];
      p[2] = x < 32 ? p[0] : 255;
    }
  }
  Result<std::string> jpeg = encode_jpeg(image, "mem", 95);
  ASSERT_TRUE(jpeg.ok());
  Result<ImageRgb> decoded = decode_image(*jpeg, "mem");
  ASSERT_TRUE(decoded.ok());
  const ImageRgb small = resize_image(image, 16, 8);
  ASSERT_EQ(small.width, 16);
  ASSERT_EQ(small.height, 8);
  ASSERT_EQ(small.pixels.size(), 16u * 8 * 3);
  // Half the checkerboard's light is white: 50% linear is 188 in sRGB, not 128.
  const uint8_t* grey = small.at(3, 4);
  EXPECT_NEAR(grey[0], 188, 6);
  EXPECT_NEAR(grey[2], 188, 6);
  const uint8_t* blue = small.at(12, 4);
  EXPECT_LE(blue[0], 2);
  EXPECT_GE(blue[2], 253);
  EXPECT_EQ(resize_image(image, 0, -3).width, 1);  // at least a pixel
  EXPECT_TRUE(testing::has_error(decode_image("not an image", "mem").diagnostics, "mem", 0,
                                 "not a JPEG or PNG"));
}

}  // namespace
}  // namespace semanticmesh::io
