#include "district_inputs.hpp"

#include "inputs_meet.hpp"
#include "semanticmesh/fusion/option_names.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/geodesy.hpp"

namespace semanticmesh::pipeline {

using nlohmann::ordered_json;

// Reads footprints, placements and the library, and assigns placements to footprints.
bool prepare_inputs(DistrictInputs& job, const RunOptions& o, bool warnings) {
  auto note = [&](const Diagnostics& d) {
    for (const Diagnostic& item : d) {
      if (warnings || item.severity == Severity::Error) o.events.say(item);
    }
    for (const Diagnostic& item : d) {
      if (item.severity == Severity::Warning) job.input_warnings.push_back(format(item));
    }
  };
  Result<TilesetInput> input = open_tileset_input(o.tiles);
  note(input.diagnostics);
  if (!input) return false;
  job.input = std::move(*input);
  note(job.input.tile_errors);  // each costs its own tile's buildings only
  const LocalFrame& frame = job.input.layout.frame;

  io::FootprintReadOptions fo;
  fo.id_field = o.id_field;
  fo.layer = o.layer;
  Result<FootprintSet> read = io::read_footprints(o.footprints, fo);
  note(read.diagnostics);
  if (!read) return false;
  if (read->footprints.empty()) {
    o.events.error(o.footprints, std::string("no usable building footprint (") +
                                     (read->skipped.empty()
                                          ? "the layer is empty"
                                          : "every feature was skipped: see the warnings above") +
                                     "); nothing to split the tiles by");
    return false;
  }
  Result<FootprintSet> local = tiling::footprints_in_frame(*read, frame);
  note(local.diagnostics);
  if (!local) return false;
  job.footprints = std::move(local->footprints);
  for (size_t f = 0; f < job.footprints.size(); ++f)
    job.footprint_of_id.emplace(job.footprints[f].id, static_cast<int32_t>(f));
  for (const SkippedFootprint& s : read->skipped) {
    if (!s.id.empty()) job.skipped_footprints.emplace(s.id, s.reason);
  }
  const tiling::FootprintIndex index(job.footprints);
  if (const std::optional<Diagnostic> apart =
          footprints_meet_tiles(job.input.extents, job.input.unreadable, job.footprints, index,
                                frame, o.split.tolerance, o.footprints)) {
    o.events.say(*apart);
    return false;
  }

  Result<PlacementSet> placements = io::read_placements(o.placements);
  note(placements.diagnostics);
  if (!placements) return false;
  // The readable placements and placeholders for the unread ones, in file order.
  const size_t total = placements->placements.size() + placements->unread.size();
  job.placements.reserve(total);
  size_t next_read = 0, next_unread = 0;
  for (size_t i = 0; i < total; ++i) {
    const std::vector<UnreadPlacement>& unread = placements->unread;
    if (next_unread < unread.size() && unread[next_unread].feature == i) {
      const UnreadPlacement& u = unread[next_unread++];
      Placement p;
      p.id = u.id.empty() ? "features[" + std::to_string(i) + "]" : u.id;
      p.building = u.building;
      p.component = u.component;
      job.placements.push_back(std::move(p));
      job.unread_placements.emplace(i, u.reason);
    } else {
      job.placements.push_back(std::move(placements->placements[next_read++]));
    }
  }
  if (placements->crs && !(*placements->crs == frame.crs)) {
    Result<tiling::CrsTransform> t = tiling::CrsTransform::create(*placements->crs, frame.crs);
    note(t.diagnostics);
    if (!t) return false;
    for (size_t i = 0; i < job.placements.size(); ++i) {
      if (job.unread_placements.count(i)) continue;
      Placement& p = job.placements[i];
      Result<Vec3> c = t->apply(p.centre);
      if (!c) {
        note(c.diagnostics);
        return false;
      }
      p.centre = *c;
    }
  }
  if (o.library.empty()) {
    job.library = synth::default_component_library();
  } else {
    Result<std::vector<Component>> library = io::read_component_library(o.library);
    note(library.diagnostics);
    if (!library) return false;
    job.library = std::move(*library);
  }

  job.placements_of.resize(job.footprints.size());
  for (size_t i = 0; i < job.placements.size(); ++i) {
    if (job.unread_placements.count(i)) continue;  // reported with the unassigned ones
    const Placement& p = job.placements[i];
    int32_t f = kNone;
    if (!p.building.empty()) {
      auto it = job.footprint_of_id.find(p.building);
      if (it != job.footprint_of_id.end()) f = it->second;
    } else {
      f = index.owner({p.centre[0] - frame.origin[0], p.centre[1] - frame.origin[1]},
                      o.placement_tolerance);
    }
    if (f == kNone)
      job.unassigned.push_back(i);
    else
      job.placements_of[f].push_back(i);
  }
  std::vector<Vec3> centres;
  for (size_t i = 0; i < job.placements.size(); ++i) {
    if (!job.unread_placements.count(i)) centres.push_back(job.placements[i].centre);
  }
  if (const std::optional<Diagnostic> apart = placements_meet_footprints(
          centres, centres.size() - job.unassigned.size(), job.footprints, frame, o.placements)) {
    o.events.say(*apart);
    return false;
  }
  return true;
}

ordered_json inputs_json(const RunOptions& o) {
  std::string formats;
  for (const auto& [on, name] : {std::pair{o.obj, "obj"}, {o.glb, "glb"}, {o.tiles3d, "3dtiles"}}) {
    if (!on) continue;
    if (!formats.empty()) formats += ',';
    formats += name;
  }
  return {{"tiles", o.tiles.tiles},
          {"formats", formats},
          {"srs", o.tiles.srs},
          {"origin", o.tiles.origin},
          {"lod", o.tiles.lod},
          {"footprints", o.footprints},
          {"id_field", o.id_field},
          {"layer", o.layer},
          {"placements", o.placements},
          {"library", o.library.empty() ? "(shipped)" : o.library},
          {"tolerance", o.split.tolerance},
          {"weld_tolerance", o.split.weld_tolerance},
          {"frames", fusion::frames_name(o.fuse.frames)},
          {"component_texture", fusion::texture_name(o.fuse.texture)}};
}

}  // namespace semanticmesh::pipeline
