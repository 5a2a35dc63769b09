#pragma once
// The semantics of a GLB (internal to io): one feature per semantic group present, and
// their encodings - the EXT_structural_metadata schema and property table, and the plain
// extras of each group's node.

#include <tiny_gltf.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/glb.hpp"

namespace semanticmesh::io::detail {

struct GlbFeature {
  SemanticClass semantic = SemanticClass::Unclassified;
  std::string component_id;  // the group name (node name too)
  std::string component;     // library component name, empty for surfaces
  std::string building_id;
};

struct GlbFeatures {
  std::vector<GlbFeature> features;  // in group order; ungrouped faces last
  std::vector<int32_t> of_face;      // feature index of every face
};

// Groups without faces get no feature, so feature ids are dense.
GlbFeatures collect_features(const MeshSoup& soup, const GlbOptions& options);

// The name of a class in the schema's "Semantic" enum: "Wall", "Window", "Balcony", ...
std::string_view semantic_enum_name(SemanticClass c);

// The class whose enum value that is (semantic_enum_name's inverse by value); nothing
// for a value the schema does not have.
std::optional<SemanticClass> semantic_of_enum_value(int value);

// The root EXT_structural_metadata object (schema + one property table, its columns
// appended to the buffer as 8-byte aligned views) for the features.
tinygltf::Value structural_metadata(tinygltf::Model& model, const GlbFeatures& features);

// {class, component_id, building_id, component}: the same facts as node extras.
tinygltf::Value feature_extras(const GlbFeature& feature);

}  // namespace semanticmesh::io::detail
