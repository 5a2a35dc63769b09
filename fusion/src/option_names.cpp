#include "semanticmesh/fusion/option_names.hpp"

#include <array>
#include <utility>

namespace semanticmesh::fusion {
namespace {

constexpr std::array<std::pair<FuseOptions::Frames, const char*>, 3> kFrames = {{
    {FuseOptions::Frames::Auto, "auto"},
    {FuseOptions::Frames::Surface, "surface"},
    {FuseOptions::Frames::Component, "component"},
}};
constexpr std::array<std::pair<FuseOptions::Texture, const char*>, 2> kTextures = {{
    {FuseOptions::Texture::Photo, "photo"},
    {FuseOptions::Texture::Library, "library"},
}};

template <class Table>
const char* name_in(const Table& table, typename Table::value_type::first_type value) {
  for (const auto& [v, name] : table) {
    if (v == value) return name;
  }
  return "?";
}

template <class Table>
std::optional<typename Table::value_type::first_type> value_in(const Table& table,
                                                               std::string_view name) {
  for (const auto& [v, n] : table) {
    if (name == n) return v;
  }
  return std::nullopt;
}

template <class Table>
std::vector<std::string> names_in(const Table& table) {
  std::vector<std::string> out;
  for (const auto& entry : table)
    out.emplace_back(entry.second);
  return out;
}

}  // namespace

const char* frames_name(FuseOptions::Frames frames) {
  return name_in(kFrames, frames);
}
std::optional<FuseOptions::Frames> parse_frames(std::string_view name) {
  return value_in(kFrames, name);
}
std::vector<std::string> frames_names() {
  return names_in(kFrames);
}

const char* texture_name(FuseOptions::Texture texture) {
  return name_in(kTextures, texture);
}
std::optional<FuseOptions::Texture> parse_texture(std::string_view name) {
  return value_in(kTextures, name);
}
std::vector<std::string> texture_names() {
  return names_in(kTextures);
}

}  // namespace semanticmesh::fusion
