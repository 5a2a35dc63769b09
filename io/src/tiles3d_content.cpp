// A 3D Tiles content file (b3dm or glb) -> soup (read_tiles3d_content,
// parse_tiles3d_content): the b3dm container by hand (no library reads it), the glTF
// inside through gltf_decompress and tinygltf.

#include <tiny_gltf.h>

#include <cstring>
#include <nlohmann/json.hpp>

#include "file_bytes.hpp"
#include "gltf_decompress.hpp"
#include "gltf_reader.hpp"
#include "json_file.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/io/tiles3d.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

uint32_t u32(std::string_view b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

std::string trim_padding(std::string_view s) {
  // Writers pad the feature table JSON to 8 bytes with spaces (the spec) or NULs (some).
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0'))
    s.remove_suffix(1);
  return std::string(s);
}

// The feature table's RTC_CENTER: a JSON array, or a binary reference to 3 floats.
bool rtc_center(const json& table, std::string_view binary, Vec3& out, std::string& problem) {
  const auto it = table.find("RTC_CENTER");
  if (it == table.end()) return true;
  if (it->is_array()) return detail::get_vec3(*it, out, problem);
  if (it->is_object() && it->contains("byteOffset") && (*it)["byteOffset"].is_number_unsigned()) {
    const uint64_t at = (*it)["byteOffset"].get<uint64_t>();
    if (at > binary.size() || binary.size() - at < 12) {
      problem = "RTC_CENTER's byteOffset is past the feature table's binary part";
      return false;
    }
    for (int k = 0; k < 3; ++k) {
      float v;
      std::memcpy(&v, binary.data() + at + 4 * k, 4);
      out[k] = v;
    }
    return true;
  }
  problem = "RTC_CENTER must be 3 numbers or a binary reference";
  return false;
}

// b3dm: 28-byte header, feature table (JSON, binary), batch table (skipped), the GLB.
Result<std::string_view> split_b3dm(std::string_view b, const std::string& file, Vec3& center) {
  auto fail = [&](const std::string& what) { return make_error<std::string_view>(file, 0, what); };
  if (b.size() < 28) {
    return fail("truncated b3dm: " + std::to_string(b.size()) +
                " bytes, shorter than its 28-byte header; copy the file again");
  }
  if (u32(b, 4) != 1) return fail("b3dm version " + std::to_string(u32(b, 4)) + " is not 1");
  const uint64_t length = u32(b, 8);
  if (length != b.size()) {
    return fail("b3dm header says " + std::to_string(length) + " bytes but the file has " +
                std::to_string(b.size()) +
                (length > b.size() ? " (truncated; copy it again)" : " (re-export the tile)"));
  }
  const uint64_t ft_json = u32(b, 12), ft_bin = u32(b, 16), bt_json = u32(b, 20),
                 bt_bin = u32(b, 24);
  const uint64_t glb_at = 28 + ft_json + ft_bin + bt_json + bt_bin;
  if (glb_at > length) {
    return fail("b3dm feature and batch tables (" + std::to_string(glb_at - 28) +
                " bytes) run past the file's " + std::to_string(length) +
                " bytes (a legacy or corrupt b3dm; re-export the tile)");
  }
  const std::string text = trim_padding(b.substr(28, ft_json));
  if (!text.empty()) {
    Result<json> table = detail::parse_json(text, file);
    if (!table) return {std::nullopt, std::move(table.diagnostics)};
    std::string problem;
    if (!table->is_object()) return fail("b3dm feature table JSON is not an object");
    if (!rtc_center(*table, b.substr(28 + ft_json, ft_bin), center, problem))
      return fail("b3dm feature table: " + problem);
  }
  return make_result(b.substr(glb_at), {});
}

// tinygltf fails a GLB with embedded images unless an image loader is set; ours keeps
// nothing, since gltf_images.cpp takes the bytes from the bufferView as they are.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

// GlbOptions' placement from the default scene's extras, when all of it is there.
std::optional<GlbAnchor> scene_anchor(const tinygltf::Model& model) {
  if (model.scenes.empty()) return std::nullopt;
  const tinygltf::Value& e =
      model
          .scenes[model.defaultScene >= 0 &&
                          static_cast<size_t>(model.defaultScene) < model.scenes.size()
                      ? model.defaultScene
                      : 0]
          .extras;
  auto numbers = [&](const char* key, double* out, int n) {
    const tinygltf::Value& v = e.Get(key);
    if (!v.IsArray() || v.ArrayLen() != static_cast<size_t>(n)) return false;
    for (int k = 0; k < n; ++k) {
      if (!v.Get(k).IsNumber()) return false;
      out[k] = v.Get(k).GetNumberAsDouble();
    }
    return true;
  };
  GlbAnchor a;
  if (!e.IsObject() || !numbers("origin", a.origin.data(), 3) ||
      !numbers("enu_anchor", a.enu_origin_local.data(), 3) ||
      !numbers("enu_rotation", a.enu_rotation.data(), 9))
    return std::nullopt;
  return a;
}

// parse_tiles3d_content, and with `content` the building parts (gltf_to_soup) and the
// writer's anchor.
Result<MeshSoup> parse_content(std::string_view bytes, const fs::path& file, GlbContent* content) {
  const std::string name = file.string();
  if (bytes.size() >= 4) {
    const std::string_view magic = bytes.substr(0, 4);
    if (magic == "i3dm" || magic == "pnts" || magic == "cmpt") {
      return make_error<MeshSoup>(
          name, 0, std::string(magic) + " content is not supported (b3dm or glb meshes are)");
    }
  }
  try {
    Vec3 center{0, 0, 0};
    std::string_view glb = bytes;
    if (bytes.size() >= 4 && bytes.substr(0, 4) == "b3dm") {
      Result<std::string_view> inner = split_b3dm(bytes, name, center);
      if (!inner) return {std::nullopt, std::move(inner.diagnostics)};
      glb = *inner;
    } else if (bytes.size() < 4 || bytes.substr(0, 4) != "glTF") {
      return make_error<MeshSoup>(name, 0,
                                  "neither b3dm nor binary glTF (the file starts with neither "
                                  "'b3dm' nor 'glTF'); is it a 3D Tiles content file?");
    }
    Result<std::string> plain = detail::decompress_glb(glb, name);
    if (!plain) return {std::nullopt, std::move(plain.diagnostics)};
    Diagnostics d = std::move(plain.diagnostics);
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    loader.SetImageLoader(skip_image, nullptr);
    std::string err, warn;
    if (plain->size() > std::numeric_limits<unsigned int>::max()) {
      return make_error<MeshSoup>(name, 0, "glTF over 4 GiB");
    }
    const bool ok = loader.LoadBinaryFromMemory(
        &model, &err, &warn, reinterpret_cast<const unsigned char*>(plain->data()),
        static_cast<unsigned int>(plain->size()), file.parent_path().string());
    if (!ok) {
      while (!err.empty() && err.back() == '\n')
        err.pop_back();
      d.error(name, 0, "the glTF does not load: " + err);
      return {std::nullopt, std::move(d)};
    }
    // CESIUM_RTC: the glTF's own centre, in the tile's (z-up) frame like RTC_CENTER.
    const auto rtc = model.extensions.find("CESIUM_RTC");
    if (rtc != model.extensions.end() && rtc->second.Has("center")) {
      const tinygltf::Value& c = rtc->second.Get("center");
      for (int k = 0; k < 3 && c.ArrayLen() == 3; ++k) {
        if (c.Get(k).IsNumber()) center[k] += c.Get(k).GetNumberAsDouble();
      }
    }
    MeshSoup soup =
        detail::gltf_to_soup(model, center, file, d, content ? &content->group_features : nullptr);
    if (content) content->anchor = scene_anchor(model);
    merge_identical_positions(soup);  // glTF's vertex per position and texcoord
    return make_result(std::move(soup), std::move(d));
  } catch (const std::exception& e) {
    // No exception leaves io: allocation failures and the JSON libraries' own throws.
    return make_error<MeshSoup>(name, 0, std::string("cannot read the content: ") + e.what());
  }
}

}  // namespace

Result<MeshSoup> parse_tiles3d_content(std::string_view bytes, const fs::path& file) {
  return parse_content(bytes, file, nullptr);
}

Result<GlbContent> read_glb(const fs::path& path) {
  Result<detail::MappedFile> file = detail::MappedFile::open(path);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  GlbContent out;
  Result<MeshSoup> soup = parse_content(file->bytes(), path, &out);
  if (!soup) return {std::nullopt, std::move(soup.diagnostics)};
  if (soup.diagnostics.has_errors()) return {std::nullopt, std::move(soup.diagnostics)};
  out.soup = std::move(*soup);
  return make_result(std::move(out), std::move(soup.diagnostics));
}

Result<MeshSoup> read_tiles3d_content(const Tiles3dContent& content) {
  Result<detail::MappedFile> file = detail::MappedFile::open(content.path);
  if (!file) return {std::nullopt, std::move(file.diagnostics)};
  Result<MeshSoup> soup = parse_tiles3d_content(file->bytes(), content.path);
  if (!soup) return soup;
  for (Vec3& p : soup->positions)
    p = apply_transform(content.transform, p);
  LocalFrame ecef;
  ecef.crs.epsg = 4978;
  soup->frame = ecef;
  return soup;
}

}  // namespace semanticmesh::io
