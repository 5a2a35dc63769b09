#pragma once
// A district job's records as values (internal to pipeline): what became of each
// placement and each building, carried through the flow graph as structs and turned into
// JSON once, for the journal (and from it report.json) and the shard manifests.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/fusion/fuse_options.hpp"

namespace semanticmesh::pipeline {

// Where a placement is on the globe, for the viewer's "fly there": WGS84 longitude and
// latitude (degrees), height (metres) of its centre, its normal in east-north-up there.
struct GlobePosition {
  double lon = 0, lat = 0, height = 0;
  Vec3 facing{0, 0, 0};
};

// One placement: tried by fusion, or not (then `result` says why, failed or rejected).
struct ComponentRecord {
  size_t index = 0;      // in the placements file (DistrictInputs::placements)
  std::string building;  // the building it went to; empty: none
  fusion::ComponentResult result;
  std::optional<GlobePosition> position;  // with GLB outputs, when the frame maps it
};

// A placement fusion did not try: `status` Failed or Rejected, and why.
ComponentRecord not_tried(size_t index, const std::string& building,
                          fusion::ComponentResult::Status status, fusion::Problem why);

struct BuildingRecord {
  std::string id;
  std::string file;       // buildings/<stem>.obj (or .glb without OBJ outputs)
  bool complete = false;  // every tile under it read whole, its textures too
  std::vector<std::string> tiles;
  size_t faces_in = 0, faces_out = 0, seam_vertices_welded = 0;
  double gamma = 0;
  std::vector<ComponentRecord> components;    // by index
  std::vector<std::string> appearance_lost;   // per tile that lost textures: what and why
  std::optional<nlohmann::ordered_json> glb;  // its GLB content (glb_output.hpp)
  double fuse_seconds = 0;
  std::optional<double> write_seconds;
  std::string write_error;  // empty: written
};

// The JSON of report.json's and the journal's records; `placements` are the district's.
nlohmann::ordered_json to_json(const ComponentRecord& c, const std::vector<Placement>& placements);
nlohmann::ordered_json to_json(const BuildingRecord& b, const std::vector<Placement>& placements);

}  // namespace semanticmesh::pipeline
