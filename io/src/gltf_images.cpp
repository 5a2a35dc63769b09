#include "gltf_images.hpp"

#include <stb/stb_image_write.h>  // the implementation is in stb_impl.cpp
#include <webp/decode.h>

#include <cstring>

#include "file_bytes.hpp"
#include "webp_cache.hpp"

namespace semanticmesh::io::detail {
namespace {

namespace fs = std::filesystem;

bool starts_with(const std::string& s, const char* magic, size_t n, size_t at = 0) {
  return s.size() >= at + n && std::memcmp(s.data() + at, magic, n) == 0;
}

void append_bytes(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data), size);
}

// WebP -> PNG, losslessly (RGB, or RGBA when the image has alpha); stb's encoder is
// deterministic, so the same file gives the same bytes.
std::string webp_to_png(const std::string& webp) {
  const auto* data = reinterpret_cast<const uint8_t*>(webp.data());
  WebPBitstreamFeatures features;
  if (WebPGetFeatures(data, webp.size(), &features) != VP8_STATUS_OK) return {};
  int width = 0, height = 0;
  const int channels = features.has_alpha ? 4 : 3;
  uint8_t* pixels = channels == 4 ? WebPDecodeRGBA(data, webp.size(), &width, &height)
                                  : WebPDecodeRGB(data, webp.size(), &width, &height);
  if (!pixels) return {};
  std::string png;
  const int ok =
      stbi_write_png_to_func(append_bytes, &png, width, height, channels, pixels, width * channels);
  WebPFree(pixels);
  return ok ? png : std::string();
}

}  // namespace

int texture_image(const tinygltf::Model& model, int texture, const fs::path& file, Diagnostics& d) {
  if (texture < 0 || static_cast<size_t>(texture) >= model.textures.size()) {
    d.warning(file.string(), 0,
              "a material names texture " + std::to_string(texture) +
                  ", which does not exist; the material goes without it",
              Lost::Appearance);
    return -1;
  }
  const tinygltf::Texture& t = model.textures[texture];
  const auto webp = t.extensions.find("EXT_texture_webp");
  if (webp != t.extensions.end() && webp->second.Has("source") &&
      webp->second.Get("source").IsInt()) {
    return webp->second.Get("source").Get<int>();
  }
  if (t.source < 0 && t.extensions.count("KHR_texture_basisu")) {
    d.warning(file.string(), 0,
              "texture " + std::to_string(texture) +
                  " is KTX2 (KHR_texture_basisu), which is not supported; its material goes "
                  "without it (re-export the tiles with JPEG or PNG textures)",
              Lost::Appearance);
    return -1;
  }
  return t.source;
}

GltfImage gltf_image(const tinygltf::Model& model, int index, const fs::path& file,
                     Diagnostics& d) {
  const std::string name = "image " + std::to_string(index);
  auto lost = [&](const std::string& why) {
    d.warning(file.string(), 0, name + ": " + why + "; its material goes without it",
              Lost::Appearance);
    return GltfImage{};
  };
  if (index < 0 || static_cast<size_t>(index) >= model.images.size()) return lost("no such image");
  const tinygltf::Image& image = model.images[index];
  std::string bytes;
  if (image.bufferView >= 0) {
    if (static_cast<size_t>(image.bufferView) >= model.bufferViews.size())
      return lost("no such bufferView");
    const tinygltf::BufferView& view = model.bufferViews[image.bufferView];
    if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size())
      return lost("no such buffer");
    const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
    if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
      return lost("its bufferView runs past its buffer");
    bytes.assign(reinterpret_cast<const char*>(data.data()) + view.byteOffset, view.byteLength);
  } else if (image.uri.rfind("data:", 0) == 0) {
    return lost("data: URIs are not read");
  } else if (!image.uri.empty()) {
    Result<std::string> read = read_file_bytes(file.parent_path() / image.uri);
    if (!read) return lost("cannot read " + image.uri);
    bytes = std::move(*read);
  } else {
    return lost("neither a bufferView nor a uri");
  }
  GltfImage out;
  if (starts_with(bytes, "\xFF\xD8\xFF", 3)) {
    out.extension = "jpg";
  } else if (starts_with(bytes, "\x89PNG\r\n\x1A\n", 8)) {
    out.extension = "png";
  } else if (starts_with(bytes, "RIFF", 4) && starts_with(bytes, "WEBP", 4, 8)) {
    auto webp = std::make_shared<const std::string>(std::move(bytes));
    std::shared_ptr<const std::string> png = remembered_png(*webp);
    if (!png) png = std::make_shared<const std::string>(webp_to_png(*webp));
    if (png->empty()) return lost("the WebP image does not decode");
    remember_webp_source(png, webp);  // written as WebP again: these bytes, not a second loss
    out.extension = "png";
    out.bytes = std::move(png);
    return out;
  } else if (starts_with(bytes, "\xABKTX 20\xBB", 8)) {
    return lost("KTX2 (basisu) images are not supported (re-export with JPEG or PNG)");
  } else {
    return lost("neither JPEG, PNG nor WebP");
  }
  out.bytes = std::make_shared<const std::string>(std::move(bytes));
  return out;
}

}  // namespace semanticmesh::io::detail
