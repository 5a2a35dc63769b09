#include "glb_meshopt.hpp"

#include <meshoptimizer.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

namespace semanticmesh::io::detail {
namespace {

using nlohmann::ordered_json;

uint32_t u32(const std::string& s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);
  return v;
}

void put_u32(std::string& s, uint32_t v) {
  char b[4];
  std::memcpy(b, &v, 4);
  s.append(b, 4);
}

void pad_to_8(std::string& s, char with) {
  while (s.size() % 8 != 0)
    s.push_back(with);
}

}  // namespace

Result<std::string> meshopt_pack(const std::string& glb, const std::vector<MeshoptView>& views,
                                 const std::string& file) {
  // Header (12 bytes), JSON chunk (8 + n), BIN chunk (8 + m): what tinygltf wrote.
  if (glb.size() < 28 || glb.compare(0, 4, "glTF") != 0)
    return make_error<std::string>(file, 0, "internal error: not a GLB to compress");
  const uint32_t json_length = u32(glb, 12);
  const size_t bin_at = 20 + static_cast<size_t>(json_length);
  if (bin_at + 8 > glb.size())
    return make_error<std::string>(file, 0, "internal error: a GLB without its BIN chunk");
  const uint32_t bin_length = u32(glb, bin_at);
  const std::string_view bin(glb.data() + bin_at + 8, bin_length);
  ordered_json j = ordered_json::parse(glb.begin() + 20, glb.begin() + 20 + json_length);

  std::map<int, const MeshoptView*> compressed;
  for (const MeshoptView& v : views)
    compressed[v.view] = &v;
  std::string out_bin;
  size_t fallback_size = 0;
  ordered_json& buffer_views = j["bufferViews"];
  for (size_t i = 0; i < buffer_views.size(); ++i) {
    ordered_json& bv = buffer_views[i];
    const size_t offset = bv.value("byteOffset", size_t{0});
    const size_t length = bv["byteLength"].get<size_t>();
    if (offset + length > bin.size())
      return make_error<std::string>(file, 0, "internal error: a bufferView past the BIN chunk");
    const auto* data = reinterpret_cast<const unsigned char*>(bin.data() + offset);
    pad_to_8(out_bin, '\0');
    const auto it = compressed.find(static_cast<int>(i));
    if (it == compressed.end()) {  // property table, images: as they are
      bv["byteOffset"] = out_bin.size();
      out_bin.append(reinterpret_cast<const char*>(data), length);
      continue;
    }
    const MeshoptView& v = *it->second;
    std::vector<unsigned char> encoded;
    if (v.indices) {
      std::vector<uint32_t> indices(v.count);
      for (size_t k = 0; k < v.count; ++k) {
        if (v.stride == 2) {
          uint16_t x = 0;
          std::memcpy(&x, data + 2 * k, 2);
          indices[k] = x;
        } else {
          std::memcpy(&indices[k], data + 4 * k, 4);
        }
      }
      size_t vertex_count = 0;
      for (uint32_t x : indices)
        vertex_count = std::max<size_t>(vertex_count, x + 1);
      encoded.resize(meshopt_encodeIndexBufferBound(v.count, vertex_count));
      encoded.resize(
          meshopt_encodeIndexBuffer(encoded.data(), encoded.size(), indices.data(), v.count));
    } else {
      encoded.resize(meshopt_encodeVertexBufferBound(v.count, v.stride));
      encoded.resize(
          meshopt_encodeVertexBuffer(encoded.data(), encoded.size(), data, v.count, v.stride));
    }
    ordered_json ext = {{"buffer", 0},
                        {"byteOffset", out_bin.size()},
                        {"byteLength", encoded.size()},
                        {"byteStride", v.stride},
                        {"count", v.count},
                        {"mode", v.indices ? "TRIANGLES" : "ATTRIBUTES"}};
    out_bin.append(reinterpret_cast<const char*>(encoded.data()), encoded.size());
    fallback_size = (fallback_size + 7) / 8 * 8;
    bv["buffer"] = 1;
    bv["byteOffset"] = fallback_size;
    fallback_size += length;
    bv["extensions"]["EXT_meshopt_compression"] = std::move(ext);
  }
  pad_to_8(out_bin, '\0');
  j["buffers"][0]["byteLength"] = out_bin.size();
  if (j["buffers"].size() != 1)
    return make_error<std::string>(file, 0, "internal error: a GLB of more than one buffer");
  j["buffers"].push_back({{"byteLength", std::max<size_t>(fallback_size, 1)},
                          {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
    if (!j.contains(list)) j[list] = ordered_json::array();
    j[list].push_back("EXT_meshopt_compression");
  }

  // The JSON chunk padded with spaces so that BIN starts on an 8-byte boundary (the
  // header is 12 bytes, the chunk header 8: JSON must end at a multiple of 8).
  std::string json_text = j.dump();
  while ((20 + json_text.size()) % 8 != 0)
    json_text.push_back(' ');
  std::string out = "glTF";
  put_u32(out, 2);
  put_u32(out, static_cast<uint32_t>(12 + 8 + json_text.size() + 8 + out_bin.size()));
  put_u32(out, static_cast<uint32_t>(json_text.size()));
  out += "JSON";
  out += json_text;
  put_u32(out, static_cast<uint32_t>(out_bin.size()));
  out.append("BIN\0", 4);
  out += out_bin;
  return make_result(std::move(out), {});
}

}  // namespace semanticmesh::io::detail
