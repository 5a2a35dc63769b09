#pragma once
// The names of FuseOptions' enums as the command line takes them and the reports print
// them, and of the kinds of Failure as the reports print them ("failure"): one table per
// enum, so that parsing and printing cannot drift apart.
// Thread safety: free functions over constant tables.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semanticmesh/fusion/fuse_options.hpp"

namespace semanticmesh::fusion {

const char* frames_name(FuseOptions::Frames frames);                     // "auto", "surface", ...
std::optional<FuseOptions::Frames> parse_frames(std::string_view name);  // nullopt: unknown
std::vector<std::string> frames_names();                                 // in the enum's order

const char* texture_name(FuseOptions::Texture texture);  // "photo", "library"
std::optional<FuseOptions::Texture> parse_texture(std::string_view name);
std::vector<std::string> texture_names();

const char* failure_name(Failure failure);  // "none", "unknown_component", ...
std::optional<Failure> parse_failure(std::string_view name);
std::vector<std::string> failure_names();

}  // namespace semanticmesh::fusion
