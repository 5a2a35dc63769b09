#pragma once
// The semantics of a GLB (internal to io): one feature per semantic group present, and
// their encodings - the EXT_structural_metadata schema and property table, and the plain
// extras of each group's node.

#include <tiny_gltf.h>

#include <cstdint>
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
};

struct GlbFeatures {
  std::vector<GlbFeature> features;  // in group order; ungrouped faces last
  std::vector<int32_t> of_face;      // feature index of every face
};

// Groups without faces get no feature, so feature ids are dense.
GlbFeatures collect_features(const MeshSoup& soup, const GlbOptions& options);

// The name of a class in the schema's "Semantic" enum: "Wall", "Window", "Balcony", ...
std::string_view semantic_enum_name(SemanticClass c);

// The root EXT_structural_metadata object (schema + one property table, its columns
// appended to the buffer as 8-byte aligned views) for the features.
tinygltf::Value structural_metadata(tinygltf::Model& model, const GlbFeatures& features,
                                    const std::string& building_id);

// {class, component_id, building_id, component}: the same facts as node extras.
tinygltf::Value feature_extras(const GlbFeature& feature, const std::string& building_id);

}  // namespace semanticmesh::io::detail
