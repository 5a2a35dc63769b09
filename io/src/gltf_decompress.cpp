#include "gltf_decompress.hpp"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "json_file.hpp"

namespace semanticmesh::io::detail {
namespace {

using nlohmann::json;

constexpr uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr uint32_t kJsonChunk = 0x4E4F534A;
constexpr uint32_t kBinChunk = 0x004E4942;
// Decoded data beyond this is refused: a hostile count must not allocate the machine away.
constexpr uint64_t kMaxDecodedBytes = uint64_t{1} << 31;

// The extensions whose meaning we read or that change nothing we read.
const std::set<std::string> kKnownRequired = {
    "KHR_draco_mesh_compression", "EXT_meshopt_compression", "KHR_mesh_quantization",
    "KHR_texture_transform",      "KHR_materials_unlit",     "CESIUM_RTC",
    "EXT_texture_webp",           "KHR_texture_basisu",      "EXT_mesh_features",
    "EXT_structural_metadata"};

uint32_t u32(std::string_view b, size_t at) {
  uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;  // little-endian, like every machine we build for
}

struct Glb {
  std::string_view json;
  std::string_view bin;  // empty when there is no BIN chunk
};

Result<Glb> split_glb(std::string_view b, const std::string& file) {
  auto fail = [&](const std::string& what) { return make_error<Glb>(file, 0, what); };
  if (b.size() < 12 || u32(b, 0) != kGlbMagic) {
    return fail(
        "not a binary glTF (no 'glTF' magic at the start of the glTF part); re-export "
        "the tile as glb 2.0");
  }
  const uint32_t version = u32(b, 4);
  if (version == 1) {
    return fail(
        "glTF 1.0 content is not supported; upgrade the tile set to glTF 2.0 (e.g. "
        "3d-tiles-tools upgrade)");
  }
  if (version != 2) return fail("glTF version " + std::to_string(version) + " is not 2");
  const uint64_t length = u32(b, 8);
  if (length > b.size()) {
    return fail("truncated glTF: its header says " + std::to_string(length) + " bytes, only " +
                std::to_string(b.size()) + " are there; the file is cut short, copy it again");
  }
  if (length < 20 || u32(b, 16) != kJsonChunk) return fail("glTF without a JSON chunk");
  const uint64_t json_length = u32(b, 12);
  if (20 + json_length > length) {
    return fail("glTF JSON chunk of " + std::to_string(json_length) +
                " bytes runs past the end of the glTF (" + std::to_string(length) + " bytes)");
  }
  Glb glb;
  glb.json = b.substr(20, json_length);
  const uint64_t bin_at = 20 + ((json_length + 3) & ~uint64_t{3});
  if (bin_at + 8 <= length && u32(b, bin_at + 4) == kBinChunk) {
    const uint64_t bin_length = u32(b, bin_at);
    if (bin_at + 8 + bin_length > length) {
      return fail("glTF BIN chunk of " + std::to_string(bin_length) +
                  " bytes runs past the end of the glTF (" + std::to_string(length) + " bytes)");
    }
    glb.bin = b.substr(bin_at + 8, bin_length);
  }
  return make_result(std::move(glb), {});
}

// A non-negative integer member, or `fallback` when absent; -1 when malformed.
int64_t get_index(const json& o, const char* key, int64_t fallback = -1) {
  const auto it = o.find(key);
  if (it == o.end()) return fallback;
  if (!it->is_number_integer() && !it->is_number_unsigned()) return -1;
  const int64_t v = it->get<int64_t>();
  return v < 0 ? -1 : v;
}

const json* find_extension(const json& o, const char* name) {
  const auto ext = o.find("extensions");
  if (ext == o.end() || !ext->is_object()) return nullptr;
  const auto it = ext->find(name);
  return it == ext->end() || !it->is_object() ? nullptr : &*it;
}

void erase_extension(json& o, const char* name) {
  auto ext = o.find("extensions");
  if (ext == o.end() || !ext->is_object()) return;
  ext->erase(name);
  if (ext->empty()) o.erase("extensions");
}

void erase_name(json& j, const char* list, const char* name) {
  auto it = j.find(list);
  if (it == j.end() || !it->is_array()) return;
  for (size_t i = it->size(); i-- > 0;) {
    if ((*it)[i] == name) it->erase(i);
  }
  if (it->empty()) j.erase(list);
}

class Decompressor {
 public:
  Decompressor(json& j, std::string_view bin, const std::string& file, Diagnostics& d)
      : j_(j), file_(file), d_(d), bin_(bin) {}

  bool meshopt() {
    json& views = j_["bufferViews"];
    for (size_t v = 0; v < views.size(); ++v) {
      const json* ext = find_extension(views[v], "EXT_meshopt_compression");
      if (ext && !decode_meshopt_view(v, *ext)) return false;
      if (ext) erase_extension(views[v], "EXT_meshopt_compression");
    }
    return drop_fallback_buffers();
  }

  bool draco() {
    json& meshes = j_["meshes"];
    for (size_t m = 0; m < meshes.size(); ++m) {
      if (!meshes[m].is_object() || !meshes[m].contains("primitives")) continue;
      json& primitives = meshes[m]["primitives"];
      if (!primitives.is_array()) continue;
      for (size_t p = 0; p < primitives.size(); ++p) {
        if (!primitives[p].is_object()) continue;
        const json* ext = find_extension(primitives[p], "KHR_draco_mesh_compression");
        if (!ext) continue;
        const json copy = *ext;
        if (!decode_draco(primitives[p], copy, m, p)) return false;
        erase_extension(primitives[p], "KHR_draco_mesh_compression");
      }
    }
    return true;
  }

  // The new BIN chunk (the old one, then the decoded views) and buffer 0 sized to it.
  std::string finish() {
    if (out_.empty()) out_.assign(bin_);
    j_["buffers"][0]["byteLength"] = out_.size();
    return std::move(out_);
  }

 private:
  bool fail(const std::string& what) {
    d_.error(file_, 0, what);
    return false;
  }

  // The bytes [offset, offset + length) of buffer `b`, which must be the BIN chunk.
  bool bin_range(int64_t b, uint64_t offset, uint64_t length, const std::string& who,
                 std::string_view& out) {
    if (b != 0 || bin_.empty() || j_["buffers"][0].contains("uri")) {
      return fail(who + " reads buffer " + std::to_string(b) +
                  ", not the GLB's binary chunk; only embedded buffers are read");
    }
    const std::string_view data = out_.empty() ? bin_ : std::string_view(out_);
    if (offset > data.size() || length > data.size() - offset) {
      return fail(who + " (bytes " + std::to_string(offset) + " + " + std::to_string(length) +
                  ") runs past the binary chunk's " + std::to_string(data.size()) + " bytes");
    }
    out = data.substr(offset, length);
    return true;
  }

  // Appends `bytes` to the output BIN at a multiple of 8; returns the offset.
  size_t append(const void* bytes, size_t size) {
    if (out_.empty()) out_.assign(bin_);
    out_.resize((out_.size() + 7) & ~size_t{7}, '\0');
    const size_t at = out_.size();
    out_.append(static_cast<const char*>(bytes), size);
    return at;
  }

  bool decode_meshopt_view(size_t v, const json& ext) {
    const std::string who = "bufferView " + std::to_string(v) + " (EXT_meshopt_compression)";
    const int64_t buffer = get_index(ext, "buffer");
    const int64_t offset = get_index(ext, "byteOffset", 0);
    const int64_t length = get_index(ext, "byteLength");
    const int64_t stride = get_index(ext, "byteStride");
    const int64_t count = get_index(ext, "count");
    if (buffer < 0 || offset < 0 || length < 0 || stride <= 0 || count < 0) {
      return fail(who +
                  ": buffer, byteLength, byteStride and count must be non-negative "
                  "integers");
    }
    const std::string mode = ext.value("mode", std::string());
    const std::string filter = ext.contains("filter") && ext["filter"].is_string()
                                   ? ext["filter"].get<std::string>()
                                   : "NONE";
    const uint64_t size = static_cast<uint64_t>(count) * static_cast<uint64_t>(stride);
    if (stride > 256 || size > kMaxDecodedBytes) return fail(who + ": too large to decode");
    std::string_view src;
    if (!bin_range(buffer, offset, length, who, src)) return false;
    std::string dst(size, '\0');
    const auto* in = reinterpret_cast<const unsigned char*>(src.data());
    int rc = -1;
    // meshoptimizer asserts its preconditions; checked here, since a file must not abort us.
    if (mode == "ATTRIBUTES") {
      if (stride % 4 != 0) return fail(who + ": ATTRIBUTES byteStride must be a multiple of 4");
      rc = meshopt_decodeVertexBuffer(dst.data(), count, stride, in, src.size());
    } else if (mode == "TRIANGLES" || mode == "INDICES") {
      if (stride != 2 && stride != 4) return fail(who + ": index byteStride must be 2 or 4");
      if (mode == "TRIANGLES" && count % 3 != 0)
        return fail(who + ": TRIANGLES count must be a multiple of 3");
      rc = mode == "TRIANGLES"
               ? meshopt_decodeIndexBuffer(dst.data(), count, stride, in, src.size())
               : meshopt_decodeIndexSequence(dst.data(), count, stride, in, src.size());
    } else {
      return fail(who + ": unknown mode '" + mode + "'");
    }
    if (rc != 0) return fail(who + ": the compressed data does not decode (corrupt file?)");
    if (filter == "OCTAHEDRAL") {
      if (stride != 4 && stride != 8) return fail(who + ": OCTAHEDRAL byteStride must be 4 or 8");
      meshopt_decodeFilterOct(dst.data(), count, stride);
    } else if (filter == "QUATERNION") {
      if (stride != 8) return fail(who + ": QUATERNION byteStride must be 8");
      meshopt_decodeFilterQuat(dst.data(), count, stride);
    } else if (filter == "EXPONENTIAL") {
      meshopt_decodeFilterExp(dst.data(), count, stride);
    } else if (filter != "NONE") {
      return fail(who + ": unknown filter '" + filter + "'");
    }
    json& view = j_["bufferViews"][v];
    const int64_t view_length = get_index(view, "byteLength");
    if (view_length < 0 || static_cast<uint64_t>(view_length) < size) {
      return fail(who + ": byteLength smaller than the decoded count * byteStride");
    }
    dst.resize(view_length, '\0');
    view["buffer"] = 0;
    view["byteOffset"] = append(dst.data(), dst.size());
    return true;
  }

  // The meshopt fallback buffers hold no bytes in a GLB (tinygltf would refuse them), and
  // no view reads them once the compressed views are decoded.
  bool drop_fallback_buffers() {
    json& buffers = j_["buffers"];
    std::vector<int64_t> renumber(buffers.size(), -1);
    json kept = json::array();
    for (size_t b = 0; b < buffers.size(); ++b) {
      const json* ext = find_extension(buffers[b], "EXT_meshopt_compression");
      if (ext && ext->value("fallback", false) && b != 0) continue;
      renumber[b] = static_cast<int64_t>(kept.size());
      kept.push_back(buffers[b]);
    }
    for (size_t v = 0; v < j_["bufferViews"].size(); ++v) {
      json& view = j_["bufferViews"][v];
      const int64_t b = get_index(view, "buffer");
      if (b < 0 || static_cast<size_t>(b) >= renumber.size() || renumber[b] < 0) {
        return fail("bufferView " + std::to_string(v) +
                    " reads a meshopt fallback buffer, which holds no data, or no buffer");
      }
      view["buffer"] = renumber[b];
    }
    buffers = std::move(kept);
    return true;
  }

  template <class T>
  bool convert(const draco::PointAttribute& att, uint32_t points, int components, size_t& view) {
    std::vector<T> values(static_cast<size_t>(points) * components);
    for (uint32_t i = 0; i < points; ++i) {
      const draco::AttributeValueIndex at = att.mapped_index(draco::PointIndex(i));
      if (at.value() >= att.size() || !att.ConvertValue<T>(at, static_cast<int8_t>(components),
                                                           &values[size_t{i} * components]))
        return false;
    }
    view = add_view(values.data(), values.size() * sizeof(T));
    return true;
  }

  size_t add_view(const void* data, size_t size) {
    json& views = j_["bufferViews"];
    views.push_back({{"buffer", 0}, {"byteOffset", append(data, size)}, {"byteLength", size}});
    return views.size() - 1;
  }

  bool decode_draco(json& primitive, const json& ext, size_t m, size_t p) {
    const std::string who = "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) +
                            "] (KHR_draco_mesh_compression)";
    json& views = j_["bufferViews"];
    json& accessors = j_["accessors"];
    const int64_t v = get_index(ext, "bufferView");
    if (v < 0 || static_cast<size_t>(v) >= views.size() || !views[v].is_object())
      return fail(who + ": no such bufferView");
    const json& view = views[v];
    std::string_view src;
    const int64_t length = get_index(view, "byteLength");
    if (length < 0) return fail(who + ": its bufferView has no byteLength");
    if (!bin_range(get_index(view, "buffer"), get_index(view, "byteOffset", 0), length, who, src))
      return false;
    draco::DecoderBuffer buffer;
    buffer.Init(src.data(), src.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
    if (!decoded.ok() || !decoded.value()) {
      return fail(who + ": the Draco data does not decode (" +
                  (decoded.ok() ? std::string("not a mesh") : decoded.status().error_msg_string()) +
                  ")");
    }
    const draco::Mesh& mesh = *decoded.value();
    const uint64_t faces = mesh.num_faces(), points = mesh.num_points();
    if (faces * 12 > kMaxDecodedBytes || points * 64 > kMaxDecodedBytes)
      return fail(who + ": too large to decode");
    std::vector<uint32_t> indices;
    indices.reserve(faces * 3);
    for (draco::FaceIndex f(0); f < mesh.num_faces(); ++f) {
      for (int k = 0; k < 3; ++k)
        indices.push_back(mesh.face(f)[k].value());
    }
    const size_t index_view = add_view(indices.data(), indices.size() * sizeof(uint32_t));
    json index_accessor = {{"bufferView", index_view},
                           {"componentType", 5125},
                           {"count", indices.size()},
                           {"type", "SCALAR"}};
    const int64_t ia = get_index(primitive, "indices");
    if (ia >= 0 && static_cast<size_t>(ia) < accessors.size()) {
      accessors[ia] = std::move(index_accessor);
    } else {
      accessors.push_back(std::move(index_accessor));
      primitive["indices"] = accessors.size() - 1;
    }
    const auto names = ext.find("attributes");
    if (names == ext.end() || !names->is_object()) return fail(who + ": no attributes");
    for (const auto& [name, id] : names->items()) {
      const json& attributes = primitive["attributes"];
      const int64_t a = attributes.is_object() ? get_index(attributes, name.c_str()) : -1;
      if (a < 0 || static_cast<size_t>(a) >= accessors.size() || !accessors[a].is_object())
        return fail(who + ": attribute " + name + " has no accessor");
      if (!id.is_number_unsigned()) return fail(who + ": attribute " + name + " id not an integer");
      const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(id.get<uint32_t>());
      json& accessor = accessors[a];
      const std::string type = accessor.value("type", std::string());
      const int components = type == "SCALAR" ? 1
                             : type == "VEC2" ? 2
                             : type == "VEC3" ? 3
                             : type == "VEC4" ? 4
                                              : 0;
      if (!att || components == 0 || att->num_components() != components)
        return fail(who + ": attribute " + name + " is not in the Draco data as its accessor says");
      size_t out = 0;
      bool ok = false;
      switch (get_index(accessor, "componentType")) {
        case 5120:
          ok = convert<int8_t>(*att, mesh.num_points(), components, out);
          break;
        case 5121:
          ok = convert<uint8_t>(*att, mesh.num_points(), components, out);
          break;
        case 5122:
          ok = convert<int16_t>(*att, mesh.num_points(), components, out);
          break;
        case 5123:
          ok = convert<uint16_t>(*att, mesh.num_points(), components, out);
          break;
        case 5125:
          ok = convert<uint32_t>(*att, mesh.num_points(), components, out);
          break;
        case 5126:
          ok = convert<float>(*att, mesh.num_points(), components, out);
          break;
        default:
          break;
      }
      if (!ok) return fail(who + ": attribute " + name + " does not convert to its accessor");
      accessor["bufferView"] = out;
      accessor["count"] = mesh.num_points();
      accessor.erase("byteOffset");
    }
    return true;
  }

  json& j_;
  const std::string& file_;
  Diagnostics& d_;
  std::string_view bin_;
  std::string out_;  // the new BIN chunk, once something was decoded
};

bool has_extension_in(const json& j, const char* list, const char* name) {
  const auto it = j.find(list);
  if (it == j.end() || !it->is_array()) return false;
  for (const json& e : *it) {
    if (e == name) return true;
  }
  return false;
}

bool is_array_of_objects(const json& j, const char* key) {
  const auto it = j.find(key);
  if (it == j.end()) return true;
  if (!it->is_array()) return false;
  for (const json& e : *it) {
    if (!e.is_object()) return false;
  }
  return true;
}

void put_u32(std::string& s, uint32_t v) {
  s.append(reinterpret_cast<const char*>(&v), 4);
}

// A GLB container around `text` and `bin`: written by hand, since tinygltf only writes
// a whole Model and the JSON must pass through as we patched it.
std::string make_glb(std::string text, std::string bin) {
  text.resize((text.size() + 3) & ~size_t{3}, ' ');
  bin.resize((bin.size() + 3) & ~size_t{3}, '\0');
  std::string out;
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  put_u32(out, static_cast<uint32_t>(text.size()));
  put_u32(out, kJsonChunk);
  out += text;
  put_u32(out, static_cast<uint32_t>(bin.size()));
  put_u32(out, kBinChunk);
  out += bin;
  return out;
}

// Every bufferView inside its buffer: tinygltf 2.7 indexes a view's bytes unchecked when
// it hands an image over, so a view past its buffer must not reach it.
bool views_fit(const json& j, const std::string& file, Diagnostics& d) {
  const auto views = j.find("bufferViews");
  const auto buffers = j.find("buffers");
  if (views == j.end()) return true;
  if (!views->is_array() || buffers == j.end() || !buffers->is_array()) {
    d.error(file, 0, "glTF bufferViews without buffers");
    return false;
  }
  for (size_t v = 0; v < views->size(); ++v) {
    const json& view = (*views)[v];
    const int64_t b = view.is_object() ? get_index(view, "buffer") : -1;
    const int64_t offset = view.is_object() ? get_index(view, "byteOffset", 0) : -1;
    const int64_t length = view.is_object() ? get_index(view, "byteLength") : -1;
    const int64_t size =
        b >= 0 && static_cast<size_t>(b) < buffers->size() && (*buffers)[b].is_object()
            ? get_index((*buffers)[b], "byteLength")
            : -1;
    if (size < 0 || offset < 0 || length < 0 || offset > size || length > size - offset) {
      d.error(file, 0,
              "glTF bufferView " + std::to_string(v) +
                  " lies outside its buffer (a corrupt file; re-export the tile)");
      return false;
    }
  }
  return true;
}

}  // namespace

Result<std::string> decompress_glb(std::string_view bytes, const std::string& file) {
  Result<Glb> glb = split_glb(bytes, file);
  if (!glb) return {std::nullopt, std::move(glb.diagnostics)};
  Result<json> parsed = parse_json(glb->json, file);
  if (!parsed) return {std::nullopt, std::move(parsed.diagnostics)};
  json& j = *parsed;
  if (!j.is_object()) return make_error<std::string>(file, 0, "glTF JSON is not an object");
  const auto required = j.find("extensionsRequired");
  if (required != j.end() && required->is_array()) {
    for (const json& e : *required) {
      if (!e.is_string() || kKnownRequired.count(e.get<std::string>()) == 0) {
        return make_error<std::string>(
            file, 0,
            "the glTF requires the extension " + (e.is_string() ? e.get<std::string>() : e.dump()) +
                ", which is not supported; re-export the tile without it");
      }
    }
  }
  Diagnostics d;
  if (!views_fit(j, file, d)) return {std::nullopt, std::move(d)};
  const bool meshopt = has_extension_in(j, "extensionsUsed", "EXT_meshopt_compression") ||
                       has_extension_in(j, "extensionsRequired", "EXT_meshopt_compression");
  const bool draco = has_extension_in(j, "extensionsUsed", "KHR_draco_mesh_compression") ||
                     has_extension_in(j, "extensionsRequired", "KHR_draco_mesh_compression");
  if (!meshopt && !draco) return make_result(std::string(bytes.substr(0, u32(bytes, 8))), {});
  for (const char* key : {"buffers", "bufferViews", "accessors", "meshes"}) {
    if (!is_array_of_objects(j, key))
      return make_error<std::string>(file, 0, std::string("glTF ") + key + " is malformed");
  }
  if (!j.contains("buffers") || j["buffers"].empty())
    return make_error<std::string>(file, 0, "compressed glTF without buffers");
  for (const char* key : {"bufferViews", "accessors", "meshes"}) {
    if (!j.contains(key)) j[key] = json::array();
  }
  std::string bin;
  try {
    Decompressor decompressor(j, glb->bin, file, d);
    if (meshopt && !decompressor.meshopt()) return {std::nullopt, std::move(d)};
    if (draco && !decompressor.draco()) return {std::nullopt, std::move(d)};
    bin = decompressor.finish();
  } catch (const json::exception& e) {
    // A member of the wrong type (a string where a number belongs): nlohmann throws.
    return make_error<std::string>(file, 0, std::string("malformed glTF JSON: ") + e.what());
  }
  for (const char* name : {"EXT_meshopt_compression", "KHR_draco_mesh_compression"}) {
    erase_name(j, "extensionsUsed", name);
    erase_name(j, "extensionsRequired", name);
  }
  if (!views_fit(j, file, d)) return {std::nullopt, std::move(d)};
  return make_result(
      make_glb(j.dump(-1, ' ', false, json::error_handler_t::replace), std::move(bin)),
      std::move(d));
}

}  // namespace semanticmesh::io::detail
