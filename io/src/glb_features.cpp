#include "glb_features.hpp"

#include <array>
#include <cstring>
#include <limits>

#include "glb_buffer.hpp"

namespace semanticmesh::io::detail {

namespace {

using Object = tinygltf::Value::Object;
using Array = tinygltf::Value::Array;

struct EnumValue {
  SemanticClass semantic;
  std::string_view name;
  int value;
};

// Written out rather than derived from SemanticClass's order: the values are a file
// format now, and must not move if the enum in core ever does.
constexpr std::array<EnumValue, kSemanticClassCount> kSemanticEnum{{
    {SemanticClass::WallSurface, "Wall", 0},
    {SemanticClass::RoofSurface, "Roof", 1},
    {SemanticClass::GroundSurface, "Ground", 2},
    {SemanticClass::Window, "Window", 3},
    {SemanticClass::Door, "Door", 4},
    {SemanticClass::BuildingInstallation, "Balcony", 5},
    {SemanticClass::Unclassified, "Unclassified", 6},
}};

const EnumValue& enum_value(SemanticClass c) {
  for (const EnumValue& e : kSemanticEnum) {
    if (e.semantic == c) return e;
  }
  return kSemanticEnum.back();
}

tinygltf::Value str(std::string_view s) {
  return tinygltf::Value(std::string(s));
}

tinygltf::Value schema() {
  Array values;
  for (const EnumValue& e : kSemanticEnum)
    values.emplace_back(Object{{"name", str(e.name)}, {"value", tinygltf::Value(e.value)}});
  Object semantic_enum{{"name", str("Semantic class")},
                       {"description", str("The CityGML-like class of a building part.")},
                       {"valueType", str("UINT8")},
                       {"values", tinygltf::Value(std::move(values))}};

  Object properties{
      {"semantic", tinygltf::Value(Object{{"description", str("What the part is.")},
                                          {"type", str("ENUM")},
                                          {"enumType", str("Semantic")},
                                          {"required", tinygltf::Value(true)}})},
      {"component_id",
       tinygltf::Value(Object{
           {"description", str("The part's group name in the building's OBJ: a component instance "
                               "(window_0007) or a surface class (wall).")},
           {"type", str("STRING")},
           {"required", tinygltf::Value(true)}})},
      {"building_id", tinygltf::Value(Object{{"description", str("The building's id.")},
                                             {"type", str("STRING")},
                                             {"required", tinygltf::Value(true)}})},
      // Optional with a default, so a building of surfaces alone can omit the column
      // (a property-table view may not be empty: glTF bufferViews hold at least a byte).
      {"component",
       tinygltf::Value(Object{
           {"description", str("The library component fused in (window, door, ...); empty for "
                               "photogrammetric surfaces.")},
           {"type", str("STRING")},
           {"default", str("")}})},
  };
  Object building_part{
      {"name", str("Building part")},
      {"description", str("A semantic group of a building's mesh: a surface or a component.")},
      {"properties", tinygltf::Value(std::move(properties))}};
  return tinygltf::Value(Object{
      {"id", str("semanticmesh")},
      {"name", str("SemanticMesh building parts")},
      {"version", str("1.0.0")},
      {"enums", tinygltf::Value(Object{{"Semantic", tinygltf::Value(std::move(semantic_enum))}})},
      {"classes",
       tinygltf::Value(Object{{"building_part", tinygltf::Value(std::move(building_part))}})}});
}

// A STRING column: the UTF-8 bytes one after another, and count + 1 UINT32 offsets.
tinygltf::Value string_column(tinygltf::Model& model, const std::vector<std::string>& strings) {
  std::string bytes;
  std::vector<uint32_t> offsets{0};
  for (const std::string& s : strings) {
    bytes += s;
    offsets.push_back(static_cast<uint32_t>(bytes.size()));
  }
  const int values = append_buffer_view(model, bytes.data(), bytes.size());
  const int string_offsets = append_buffer_view(model, offsets);
  return tinygltf::Value(Object{{"values", tinygltf::Value(values)},
                                {"stringOffsets", tinygltf::Value(string_offsets)},
                                {"stringOffsetType", str("UINT32")}});
}

}  // namespace

std::string_view semantic_enum_name(SemanticClass c) {
  return enum_value(c).name;
}

std::optional<SemanticClass> semantic_of_enum_value(int value) {
  for (const EnumValue& e : kSemanticEnum) {
    if (e.value == value) return e.semantic;
  }
  return std::nullopt;
}

GlbFeatures collect_features(const MeshSoup& soup, const GlbOptions& options) {
  GlbFeatures out;
  std::vector<bool> used(soup.groups.size(), false);
  bool ungrouped = false;
  for (int32_t g : soup.face_group) {
    if (g == kNone)
      ungrouped = true;
    else
      used[g] = true;
  }
  std::vector<int32_t> feature_of_group(soup.groups.size(), kNone);
  for (size_t g = 0; g < soup.groups.size(); ++g) {
    if (!used[g]) continue;
    const SemanticGroup& group = soup.groups[g];
    GlbFeature f;
    f.semantic = group.semantic;
    // A nameless group would give an empty id and node name: call it by its class.
    f.component_id = group.name.empty() ? std::string(short_name(group.semantic)) : group.name;
    if (!options.group_features.empty()) {
      f.building_id = options.group_features[g].building_id;
      f.component = options.group_features[g].component;
    } else {
      f.building_id = options.building_id;
      if (auto it = options.component_of_group.find(group.name);
          it != options.component_of_group.end())
        f.component = it->second;
    }
    feature_of_group[g] = static_cast<int32_t>(out.features.size());
    out.features.push_back(std::move(f));
  }
  const int32_t ungrouped_feature = static_cast<int32_t>(out.features.size());
  if (ungrouped) {
    GlbFeature f;
    f.component_id = std::string(short_name(SemanticClass::Unclassified));
    f.building_id = options.building_id;
    out.features.push_back(std::move(f));
  }
  out.of_face.reserve(soup.face_group.size());
  for (int32_t g : soup.face_group)
    out.of_face.push_back(g == kNone ? ungrouped_feature : feature_of_group[g]);
  return out;
}

tinygltf::Value structural_metadata(tinygltf::Model& model, const GlbFeatures& features) {
  std::vector<uint8_t> semantic;
  std::vector<std::string> component_id, building, component;
  bool any_component = false;
  for (const GlbFeature& f : features.features) {
    semantic.push_back(static_cast<uint8_t>(enum_value(f.semantic).value));
    component_id.push_back(f.component_id);
    building.push_back(f.building_id);
    component.push_back(f.component);
    any_component = any_component || !f.component.empty();
  }
  Object columns{
      {"semantic",
       tinygltf::Value(Object{{"values", tinygltf::Value(append_buffer_view(model, semantic))}})},
      {"component_id", string_column(model, component_id)},
      {"building_id", string_column(model, building)},
  };
  if (any_component) columns.emplace("component", string_column(model, component));

  Object table{{"name", str("building_parts")},
               {"class", str("building_part")},
               {"count", tinygltf::Value(static_cast<int>(features.features.size()))},
               {"properties", tinygltf::Value(std::move(columns))}};
  return tinygltf::Value(
      Object{{"schema", schema()},
             {"propertyTables", tinygltf::Value(Array{tinygltf::Value(std::move(table))})}});
}

tinygltf::Value feature_extras(const GlbFeature& feature) {
  return tinygltf::Value(Object{{"class", str(semantic_enum_name(feature.semantic))},
                                {"component_id", str(feature.component_id)},
                                {"building_id", str(feature.building_id)},
                                {"component", str(feature.component)}});
}

}  // namespace semanticmesh::io::detail
