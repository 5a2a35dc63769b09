#include "semanticmesh/io/jpeg.hpp"

#include <stb/stb_image.h>
#include <stb/stb_image_resize.h>
#include <stb/stb_image_write.h>

#include <limits>
#include <memory>
#include <string>

#include "file_bytes.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;

void append_to_string(void* context, void* data, int size) {
  static_cast<std::string*>(context)->append(static_cast<const char*>(data),
                                             static_cast<size_t>(size));
}

struct StbFree {
  void operator()(stbi_uc* p) const { stbi_image_free(p); }
};

}  // namespace

Result<std::string> encode_jpeg(const ImageRgb& image, const std::string& display_name,
                                int quality) {
  Diagnostics diags;
  if (image.width <= 0 || image.height <= 0) {
    diags.error(display_name, 0,
                "cannot write an empty image (" + std::to_string(image.width) + " x " +
                    std::to_string(image.height) + "); nothing was written");
  } else if (image.pixels.size() != static_cast<size_t>(image.width) * image.height * 3) {
    diags.error(display_name, 0,
                "image buffer has " + std::to_string(image.pixels.size()) + " bytes, expected " +
                    std::to_string(image.width) + " x " + std::to_string(image.height) +
                    " x 3; nothing was written");
  } else if (quality < 1 || quality > 100) {
    diags.error(
        display_name, 0,
        "JPEG quality " + std::to_string(quality) + " is outside 1..100; nothing was written");
  }
  if (diags.has_errors()) return {std::nullopt, std::move(diags)};
  std::string bytes;
  if (!stbi_write_jpg_to_func(&append_to_string, &bytes, image.width, image.height, 3,
                              image.pixels.data(), quality)) {
    return make_error<std::string>(
        display_name, 0, "JPEG encoding failed (image too large for JPEG's 65535 x 65535?)");
  }
  return make_result(std::move(bytes), std::move(diags));
}

Diagnostics write_jpeg(const fs::path& path, const ImageRgb& image, int quality) {
  // Encoded in memory and written in one go, so the file appears only when complete.
  Result<std::string> bytes = encode_jpeg(image, path.string(), quality);
  if (!bytes) return std::move(bytes.diagnostics);
  return detail::write_file_atomically(path, *bytes);
}

namespace {

// What read_image and image_problem both check first: the size, and that the bytes are a
// JPEG or a PNG. The kind's name, or nothing with `problem` set.
const char* image_kind(std::string_view bytes, std::string& problem) {
  if (bytes.size() > static_cast<size_t>(std::numeric_limits<int>::max())) {
    problem = "larger than 2 GB: too large for a texture";
    return nullptr;
  }
  if (bytes.starts_with("\xFF\xD8")) return "JPEG";
  if (bytes.starts_with("\x89PNG")) return "PNG";
  problem = "not a JPEG or PNG file (textures must be one of the two)";
  return nullptr;
}

}  // namespace

Result<ImageRgb> read_image(const fs::path& path) {
  Result<std::string> bytes = detail::read_file_bytes(path);
  if (!bytes) return {std::nullopt, std::move(bytes.diagnostics)};
  return decode_image(*bytes, path.string());
}

Result<ImageRgb> decode_image(std::string_view bytes, const std::string& file) {
  std::string problem;
  const char* kind = image_kind(bytes, problem);
  if (!kind) return make_error<ImageRgb>(file, 0, std::move(problem));
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = static_cast<int>(bytes.size());
  Diagnostics diags;
  int w = 0, h = 0, channels = 0;
  const bool header_ok = stbi_info_from_memory(data, size, &w, &h, &channels);
  std::unique_ptr<stbi_uc, StbFree> pixels(
      header_ok ? stbi_load_from_memory(data, size, &w, &h, &channels, 3) : nullptr);
  if (!pixels) {
    // stb_image's own reason is not given: after a JPEG fails it tries the other formats,
    // and the reason left is the last one's ("bad png sig"), which misleads.
    std::string m = "truncated or corrupt ";
    m += kind;
    m += " file: it cannot be decoded (write it again from the source image)";
    return make_error<ImageRgb>(file, 0, std::move(m));
  }
  if (channels == 2 || channels == 4) {
    diags.warning(file, 0, "alpha channel dropped: textures are read as RGB");
  }
  ImageRgb image(w, h);
  std::copy(pixels.get(), pixels.get() + image.pixels.size(), image.pixels.begin());
  return make_result(std::move(image), std::move(diags));
}

ImageRgb resize_image(const ImageRgb& image, int width, int height) {
  ImageRgb out(std::max(width, 1), std::max(height, 1));
  if (image.width <= 0 || image.height <= 0) return out;
  // sRGB-aware filtering (stb's default Mitchell/cubic filters for down- and upsampling):
  // averaging gamma-encoded values would darken fine detail.
  stbir_resize_uint8_srgb(image.pixels.data(), image.width, image.height, 0, out.pixels.data(),
                          out.width, out.height, 0, 3, STBIR_ALPHA_CHANNEL_NONE, 0);
  return out;
}

std::string image_problem(const fs::path& path) {
  Result<detail::MappedFile> file = detail::MappedFile::open(path);
  if (!file) return file.diagnostics.items().front().message;
  return image_bytes_problem(file->bytes());
}

std::optional<std::array<int, 2>> image_dimensions(std::string_view bytes) {
  std::string problem;
  if (!image_kind(bytes, problem)) return std::nullopt;
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                             static_cast<int>(bytes.size()), &w, &h, &channels))
    return std::nullopt;
  return std::array<int, 2>{w, h};
}

std::string image_bytes_problem(std::string_view bytes) {
  std::string problem;
  const char* kind = image_kind(bytes, problem);
  if (!kind) return problem;
  const bool jpeg = std::string_view(kind) == "JPEG";
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(reinterpret_cast<const stbi_uc*>(bytes.data()),
                             static_cast<int>(bytes.size()), &w, &h, &channels))
    return std::string("its ") + kind + " header cannot be read (corrupt)";
  // Writers may pad after the end marker; a few bytes of slack allow for it.
  const std::string_view tail = bytes.substr(bytes.size() - std::min<size_t>(bytes.size(), 64));
  if (tail.find(jpeg ? std::string_view("\xFF\xD9") : std::string_view("IEND")) ==
      std::string_view::npos)
    return std::string("its ") + kind + " end marker is missing: the file was cut short";
  return {};
}

}  // namespace semanticmesh::io
