#pragma once
// Texture images: JPEG out (stb_image_write), JPEG and PNG in (stb_image), as 8-bit RGB.
// Writing is deterministic: the same image and quality give the same bytes (baseline
// JPEG, 4:2:0 chroma subsampling at quality <= 90, no timestamps or metadata).
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/image.hpp"

namespace semanticmesh::io {

// quality 1..100. Errors, nothing written: an empty image, a pixel buffer whose size is
// not width * height * 3, a quality outside 1..100. All or nothing: written to
// "<path>.part" and renamed when complete.
Diagnostics write_jpeg(const std::filesystem::path& path, const ImageRgb& image, int quality = 90);
// The same JPEG in memory (a texture a tile format embeds); `display_name` names it in
// the errors, which are write_jpeg's.
Result<std::string> encode_jpeg(const ImageRgb& image, const std::string& display_name,
                                int quality = 90);

// JPEG or PNG (any bit depth; grey is expanded to RGB). An alpha channel is dropped with
// a warning. Errors: missing file, another format, a corrupt or truncated file.
Result<ImageRgb> read_image(const std::filesystem::path& path);
// The same for an image in memory; `display_name` names it in the diagnostics.
Result<ImageRgb> decode_image(std::string_view bytes, const std::string& display_name);

// Width and height from a JPEG's or PNG's header (nothing decoded); nothing when the
// bytes are neither or the header is corrupt.
std::optional<std::array<int, 2>> image_dimensions(std::string_view bytes);

// The image resampled to width x height (each at least 1), filtered in linear light
// (stb_image_resize), as a coarser level of detail's texture.
ImageRgb resize_image(const ImageRgb& image, int width, int height);

// Whether `path` looks like a whole JPEG or PNG without decoding it (a tile's texture
// may be 8k x 8k): its header parses and its end marker is there (JPEG EOI, PNG IEND),
// which is what a cut-short transfer loses. Empty when it does; else what is wrong.
std::string image_problem(const std::filesystem::path& path);
// The same for an image in memory (a texture a tile file embeds).
std::string image_bytes_problem(std::string_view bytes);

}  // namespace semanticmesh::io
