#include "osgb_texture.hpp"

#include <algorithm>
#include <cstring>
#include <osg/Texture>

namespace semanticmesh::io::detail {
namespace {

uint8_t to_byte(float v) {
  return static_cast<uint8_t>(std::clamp(v, 0.0f, 1.0f) * 255.0f + 0.5f);
}

bool is_dxt(GLenum format) {
  return format == GL_COMPRESSED_RGB_S3TC_DXT1_EXT || format == GL_COMPRESSED_RGBA_S3TC_DXT1_EXT ||
         format == GL_COMPRESSED_RGBA_S3TC_DXT3_EXT || format == GL_COMPRESSED_RGBA_S3TC_DXT5_EXT;
}

}  // namespace

std::optional<ImageRgb> image_rgb(const osg::Image& image, std::string& problem) {
  const int w = image.s(), h = image.t();
  if (w <= 0 || h <= 0 || !image.data()) {
    problem = "the image has no pixels";
    return std::nullopt;
  }
  if (w > 65535 || h > 65535) {
    problem = "the image is larger than JPEG's 65535 x 65535";
    return std::nullopt;
  }
  const GLenum format = image.getPixelFormat();
  if (image.isCompressed() && !is_dxt(format)) {
    problem = "its compressed pixel format (GL enum " + std::to_string(format) +
              ") is not one that can be decoded (only DXT1/3/5 are)";
    return std::nullopt;
  }
  const bool flip = image.getOrigin() == osg::Image::BOTTOM_LEFT;
  ImageRgb out(w, h);
  const bool bytes = image.getDataType() == GL_UNSIGNED_BYTE && !image.isCompressed();
  if (bytes && (format == GL_RGB || format == GL_RGBA)) {
    // The common case (what the jpeg and png plugins decode to), without a call per texel.
    const int step = format == GL_RGB ? 3 : 4;
    for (int y = 0; y < h; ++y) {
      const unsigned char* row = image.data(0, flip ? h - 1 - y : y);
      uint8_t* dst = out.at(0, y);
      for (int x = 0; x < w; ++x, row += step, dst += 3)
        std::memcpy(dst, row, 3);
    }
    return out;
  }
  const bool grey = format == GL_LUMINANCE || format == GL_LUMINANCE_ALPHA || format == GL_RED;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const osg::Vec4 c = image.getColor(x, flip ? h - 1 - y : y);
      uint8_t* dst = out.at(x, y);
      dst[0] = to_byte(c.r());
      dst[1] = to_byte(grey ? c.r() : c.g());
      dst[2] = to_byte(grey ? c.r() : c.b());
    }
  }
  return out;
}

}  // namespace semanticmesh::io::detail
