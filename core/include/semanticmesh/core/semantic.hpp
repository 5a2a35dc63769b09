#pragma once
// Semantic classes with their CityGML / CityJSON names, and the semantic group a face
// belongs to (class + instance id). OBJ group names carry them: "window_0007", "wall".

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace semanticmesh {

enum class SemanticClass : uint8_t {
  WallSurface,
  RoofSurface,
  GroundSurface,
  Window,
  Door,
  BuildingInstallation,  // balconies and other attached installations
  Unclassified,
};
inline constexpr int kSemanticClassCount = 7;

// "WallSurface", "Window", ... (CityGML 2.0 / CityJSON 1.1 names).
std::string_view cityjson_name(SemanticClass c);
// "wall", "window", "balcony", ...: the short name used in OBJ group names.
std::string_view short_name(SemanticClass c);
// Accepts short names and CityJSON names, case-insensitively; also common synonyms
// ("facade" -> wall, "installation" -> balcony).
std::optional<SemanticClass> parse_semantic_class(std::string_view name);

struct SemanticGroup {
  SemanticClass semantic = SemanticClass::Unclassified;
  int32_t instance = -1;  // component instance id; -1 for surface groups
  std::string name;       // the name as written (kept verbatim for round trips)

  bool operator==(const SemanticGroup&) const = default;
};

// "window_0007" -> {Window, 7}; "wall" -> {WallSurface, -1}; "tree" -> {Unclassified, -1}.
// The name is always kept as given.
SemanticGroup parse_group_name(std::string_view name);
// {Window, 7} -> "window_0007"; {WallSurface, -1} -> "wall".
std::string group_name(SemanticClass c, int32_t instance = -1);

}  // namespace semanticmesh
