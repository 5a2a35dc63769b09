#include "semanticmesh/fusion/option_names.hpp"

#include <array>
#include <utility>

namespace semanticmesh::fusion {
namespace {

// Sizes deduced (std::to_array): a hand-written size larger than the list would leave
// {value 0, nullptr} entries that the lookups below would compare with.
constexpr auto kFrames = std::to_array<std::pair<FuseOptions::Frames, const char*>>({
    {FuseOptions::Frames::Auto, "auto"},
    {FuseOptions::Frames::Surface, "surface"},
    {FuseOptions::Frames::Component, "component"},
});
constexpr auto kTextures = std::to_array<std::pair<FuseOptions::Texture, const char*>>({
    {FuseOptions::Texture::Photo, "photo"},
    {FuseOptions::Texture::Library, "library"},
});
constexpr auto kStatuses = std::to_array<std::pair<Outcome::Status, const char*>>({
    {Outcome::Status::Fused, "fused"},
    {Outcome::Status::Rejected, "rejected"},
    {Outcome::Status::Failed, "failed"},
});
constexpr auto kFailures = std::to_array<std::pair<Failure, const char*>>({
    {Failure::None, "none"},
    {Failure::UnknownComponent, "unknown_component"},
    {Failure::NoSingleRim, "no_single_rim"},
    {Failure::BadPose, "bad_pose"},
    {Failure::AbsurdSize, "absurd_size"},
    {Failure::OffTheFacade, "off_the_facade"},
    {Failure::RimOffTheSurface, "rim_off_the_surface"},
    {Failure::OverlapsAComponent, "overlaps_a_component"},
    {Failure::RimWithoutExtent, "rim_without_extent"},
    {Failure::NormalIntoTheBuilding, "normal_into_the_building"},
    {Failure::NormalOffTheWall, "normal_off_the_wall"},
    {Failure::CrossesASharpEdge, "crosses_a_sharp_edge"},
    {Failure::NoSurfaceBeyondTheRim, "no_surface_beyond_the_rim"},
    {Failure::PatchHasAHandle, "patch_has_a_handle"},
    {Failure::ParameterizationOverlaps, "parameterization_overlaps"},
    {Failure::RimLeavesThePatch, "rim_leaves_the_patch"},
    {Failure::RimVertexLost, "rim_vertex_lost"},
    {Failure::DeformationFailed, "deformation_failed"},
    {Failure::NonManifoldResult, "non_manifold_result"},
    {Failure::OpensABorder, "opens_a_border"},
    {Failure::IntersectsTheMesh, "intersects_the_mesh"},
    {Failure::CutsTheBuilding, "cuts_the_building"},
    {Failure::InternalError, "internal_error"},
    {Failure::BadOptions, "bad_options"},
    {Failure::BuildingNotAVolume, "building_not_a_volume"},
    {Failure::SolidNotAVolume, "solid_not_a_volume"},
    {Failure::RimNotSimple, "rim_not_simple"},
    {Failure::BaselineThrew, "baseline_threw"},
    {Failure::IncompleteBuilding, "incomplete_building"},
    {Failure::TooLarge, "too_large"},
    {Failure::BuildingNotManifold, "building_not_manifold"},
    {Failure::NotTried, "not_tried"},
    {Failure::TileUnreadable, "tile_unreadable"},
    {Failure::NoFacesOfTheBuilding, "no_faces_of_the_building"},
    {Failure::OnNoFootprint, "on_no_footprint"},
    {Failure::FootprintLeftOut, "footprint_left_out"},
    {Failure::UnreadablePlacement, "unreadable_placement"},
    {Failure::BuildingNotWritten, "building_not_written"},
});
// Every kind named, in enum order (the test checks the order and that names read back).
static_assert(kFailures.size() == static_cast<size_t>(Failure::BuildingNotWritten) + 1,
              "a Failure kind without its name: add it here and to docs/formats.md");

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

const char* status_name(Outcome::Status status) {
  return name_in(kStatuses, status);
}

const char* failure_name(Failure failure) {
  return name_in(kFailures, failure);
}
std::optional<Failure> parse_failure(std::string_view name) {
  return value_in(kFailures, name);
}
std::vector<std::string> failure_names() {
  return names_in(kFailures);
}

}  // namespace semanticmesh::fusion
