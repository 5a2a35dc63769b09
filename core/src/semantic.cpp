#include "semanticmesh/core/semantic.hpp"

#include <array>
#include <cctype>
#include <charconv>
#include <cstdio>

namespace semanticmesh {
namespace {

struct ClassNames {
  SemanticClass semantic;
  std::string_view cityjson;
  std::string_view short_name;
};

constexpr std::array<ClassNames, kSemanticClassCount> kNames{{
    {SemanticClass::WallSurface, "WallSurface", "wall"},
    {SemanticClass::RoofSurface, "RoofSurface", "roof"},
    {SemanticClass::GroundSurface, "GroundSurface", "ground"},
    {SemanticClass::Window, "Window", "window"},
    {SemanticClass::Door, "Door", "door"},
    {SemanticClass::BuildingInstallation, "BuildingInstallation", "balcony"},
    {SemanticClass::Unclassified, "Unclassified", "unclassified"},
}};

struct Synonym {
  std::string_view name;
  SemanticClass semantic;
};
constexpr std::array<Synonym, 5> kSynonyms{{
    {"facade", SemanticClass::WallSurface},
    {"façade", SemanticClass::WallSurface},
    {"installation", SemanticClass::BuildingInstallation},
    {"terrain", SemanticClass::GroundSurface},
    {"floor", SemanticClass::GroundSurface},
}};

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

}  // namespace

std::string_view cityjson_name(SemanticClass c) {
  return kNames[static_cast<int>(c)].cityjson;
}

std::string_view short_name(SemanticClass c) {
  return kNames[static_cast<int>(c)].short_name;
}

std::optional<SemanticClass> parse_semantic_class(std::string_view name) {
  for (const auto& n : kNames) {
    if (iequals(name, n.short_name) || iequals(name, n.cityjson)) return n.semantic;
  }
  for (const auto& s : kSynonyms) {
    if (iequals(name, s.name)) return s.semantic;
  }
  return std::nullopt;
}

SemanticGroup parse_group_name(std::string_view name) {
  SemanticGroup g;
  g.name = std::string(name);
  if (auto c = parse_semantic_class(name)) {
    g.semantic = *c;
    return g;
  }
  // "<class>_<digits>": a component instance.
  const size_t sep = name.rfind('_');
  if (sep == std::string_view::npos || sep + 1 >= name.size()) return g;
  const std::string_view digits = name.substr(sep + 1);
  int32_t instance = -1;
  auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), instance);
  if (ec != std::errc() || ptr != digits.data() + digits.size() || instance < 0) return g;
  if (auto c = parse_semantic_class(name.substr(0, sep))) {
    g.semantic = *c;
    g.instance = instance;
  }
  return g;
}

std::string group_name(SemanticClass c, int32_t instance) {
  std::string out(short_name(c));
  if (instance >= 0) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "_%04d", static_cast<int>(instance));
    out += buf;
  }
  return out;
}

}  // namespace semanticmesh
