#pragma once
// SemanticMesh's own property table read back from a glTF (internal to io): the rows of
// the `building_part` table our GLB writer puts in EXT_structural_metadata, so a level
// of detail can be made from written contents without losing which part is which.

#include <tiny_gltf.h>

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/semantic.hpp"
#include "semanticmesh/io/glb.hpp"

namespace semanticmesh::io::detail {

struct BuildingPartRow {
  SemanticClass semantic = SemanticClass::Unclassified;
  std::string component_id;  // the group name
  GlbGroupFeature feature;   // building and library component
};

// The rows of property table 0 when its class is `building_part`; nothing when the model
// has no such table (content other software wrote). Errors (`problem` set, nothing
// returned): a column outside its buffer, string offsets out of order, an unknown enum
// value.
std::optional<std::vector<BuildingPartRow>> read_building_parts(const tinygltf::Model& model,
                                                                std::string& problem);

}  // namespace semanticmesh::io::detail
