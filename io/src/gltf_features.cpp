#include "gltf_features.hpp"

#include <cstdint>
#include <cstring>
#include <string_view>

#include "glb_features.hpp"

namespace semanticmesh::io::detail {
namespace {

// The bytes of bufferView `index`, checked against its buffer.
std::optional<std::string_view> view_bytes(const tinygltf::Model& model, const tinygltf::Value& v,
                                           std::string& problem) {
  if (!v.IsInt()) {
    problem = "a property column names no bufferView";
    return std::nullopt;
  }
  const int index = v.Get<int>();
  if (index < 0 || static_cast<size_t>(index) >= model.bufferViews.size()) {
    problem =
        "a property column names bufferView " + std::to_string(index) + ", which does not exist";
    return std::nullopt;
  }
  const tinygltf::BufferView& view = model.bufferViews[index];
  if (view.buffer < 0 || static_cast<size_t>(view.buffer) >= model.buffers.size()) {
    problem = "bufferView " + std::to_string(index) + " names a buffer that does not exist";
    return std::nullopt;
  }
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset) {
    problem = "bufferView " + std::to_string(index) + " runs past its buffer";
    return std::nullopt;
  }
  return std::string_view(reinterpret_cast<const char*>(data.data()) + view.byteOffset,
                          view.byteLength);
}

// A STRING column of `count` values with UINT32 offsets, as glb_features.cpp writes it.
std::optional<std::vector<std::string>> string_column(const tinygltf::Model& model,
                                                      const tinygltf::Value& column, size_t count,
                                                      std::string& problem) {
  if (column.Has("stringOffsetType") && column.Get("stringOffsetType").IsString() &&
      column.Get("stringOffsetType").Get<std::string>() != "UINT32") {
    problem = "string offsets other than UINT32 are not read";
    return std::nullopt;
  }
  const auto values = view_bytes(model, column.Get("values"), problem);
  if (!values) return std::nullopt;
  const auto offsets = view_bytes(model, column.Get("stringOffsets"), problem);
  if (!offsets) return std::nullopt;
  if (offsets->size() < 4 * (count + 1)) {
    problem = "a string column has fewer offsets than the table has rows";
    return std::nullopt;
  }
  std::vector<std::string> out;
  uint32_t previous = 0;
  for (size_t i = 0; i <= count; ++i) {
    uint32_t at = 0;
    std::memcpy(&at, offsets->data() + 4 * i, 4);
    if (at < previous || at > values->size()) {
      problem = "a string column's offsets are out of order or past its values";
      return std::nullopt;
    }
    if (i > 0) out.emplace_back(values->substr(previous, at - previous));
    previous = at;
  }
  return out;
}

}  // namespace

std::optional<std::vector<BuildingPartRow>> read_building_parts(const tinygltf::Model& model,
                                                                std::string& problem) {
  const auto ext = model.extensions.find("EXT_structural_metadata");
  if (ext == model.extensions.end()) return std::nullopt;
  const tinygltf::Value& tables = ext->second.Get("propertyTables");
  if (!tables.IsArray() || tables.ArrayLen() == 0) return std::nullopt;
  const tinygltf::Value& table = tables.Get(0);
  if (!table.Get("class").IsString() || table.Get("class").Get<std::string>() != "building_part")
    return std::nullopt;
  const tinygltf::Value& count_value = table.Get("count");
  const tinygltf::Value& columns = table.Get("properties");
  if (!count_value.IsInt() || count_value.Get<int>() < 0 || !columns.IsObject()) {
    problem = "the building_part property table has no count or no properties";
    return std::nullopt;
  }
  const size_t count = static_cast<size_t>(count_value.Get<int>());
  std::vector<BuildingPartRow> rows(count);
  for (const char* name : {"component_id", "building_id", "component"}) {
    if (!columns.Has(name)) {
      if (std::string_view(name) == "component") continue;  // optional, default ""
      problem = std::string("the building_part property table has no ") + name;
      return std::nullopt;
    }
    const auto strings = string_column(model, columns.Get(name), count, problem);
    if (!strings) return std::nullopt;
    for (size_t i = 0; i < count; ++i) {
      std::string& into = std::string_view(name) == "component_id"  ? rows[i].component_id
                          : std::string_view(name) == "building_id" ? rows[i].feature.building_id
                                                                    : rows[i].feature.component;
      into = (*strings)[i];
    }
  }
  if (columns.Has("semantic")) {
    const auto values = view_bytes(model, columns.Get("semantic").Get("values"), problem);
    if (!values) return std::nullopt;
    if (values->size() < count) {
      problem = "the semantic column has fewer values than the table has rows";
      return std::nullopt;
    }
    for (size_t i = 0; i < count; ++i) {
      const auto c = semantic_of_enum_value(static_cast<unsigned char>((*values)[i]));
      if (!c) {
        problem = "semantic value " + std::to_string(static_cast<unsigned char>((*values)[i])) +
                  " is not in the schema's enum";
        return std::nullopt;
      }
      rows[i].semantic = *c;
    }
  }
  return rows;
}

}  // namespace semanticmesh::io::detail
