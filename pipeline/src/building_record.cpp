#include "building_record.hpp"

#include "semanticmesh/pipeline/component_record.hpp"

namespace semanticmesh::pipeline {

using nlohmann::ordered_json;

ComponentRecord not_tried(size_t index, const std::string& building,
                          fusion::ComponentResult::Status status, fusion::Problem why) {
  ComponentRecord c;
  c.index = index;
  c.building = building;
  c.result.set(status, std::move(why));
  return c;
}

ordered_json to_json(const ComponentRecord& c, const std::vector<Placement>& placements) {
  ordered_json j = {{"index", c.index}, {"building", c.building}};
  j.update(component_fields(c.result, placements[c.index]));
  j["seconds"] = {{"fuse", c.result.seconds}};
  if (c.position) {
    const GlobePosition& p = *c.position;
    j["position"] = {{"lon", p.lon},
                     {"lat", p.lat},
                     {"height", p.height},
                     {"facing", {p.facing[0], p.facing[1], p.facing[2]}}};
  }
  return j;
}

ordered_json to_json(const BuildingRecord& b, const std::vector<Placement>& placements) {
  ordered_json components = ordered_json::array();
  for (const ComponentRecord& c : b.components)
    components.push_back(to_json(c, placements));
  ordered_json seconds = {{"fuse", b.fuse_seconds}};
  if (b.write_seconds) seconds["write"] = *b.write_seconds;
  ordered_json j = {{"id", b.id},
                    {"file", b.file},
                    {"complete", b.complete},
                    {"tiles", b.tiles},
                    {"faces_in", b.faces_in},
                    {"faces_out", b.faces_out},
                    {"gamma", b.gamma},
                    {"seam_vertices_welded", b.seam_vertices_welded},
                    {"components", std::move(components)},
                    {"seconds", std::move(seconds)}};
  if (!b.appearance_lost.empty()) j["appearance_lost"] = b.appearance_lost;
  if (b.glb) j["glb"] = *b.glb;
  if (!b.write_error.empty()) j["write_error"] = b.write_error;
  return j;
}

}  // namespace semanticmesh::pipeline
