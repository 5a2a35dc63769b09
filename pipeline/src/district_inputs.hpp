#pragma once
// A district job's inputs, read once per process (internal to pipeline): the tile set,
// the footprints, the placements (each assigned to its footprint) and the library.

#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/pipeline/district_job.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {

struct DistrictInputs {
  TilesetInput input;
  std::vector<Footprint> footprints;               // in the tile set's frame
  std::vector<Placement> placements;               // centres in the tile set's CRS
  std::vector<std::vector<size_t>> placements_of;  // per footprint, in file order
  std::vector<size_t> unassigned;                  // placements on no footprint
  std::map<std::string, int32_t> footprint_of_id;
  std::vector<Component> library;
  // What the readers left out, so the report accounts for it: placements by index (a
  // placeholder holding what was legible sits at that index of `placements`, so indices
  // are the file's feature indices), footprints by id, and every warning, as printed.
  std::map<size_t, std::string> unread_placements;
  std::map<std::string, std::string> skipped_footprints;
  std::vector<std::string> input_warnings;
};

// Reads the tile set (each tile's extent), the footprints, the placements and the library,
// and assigns placements to footprints. Diagnostics go to o.events (warnings only
// with `warnings`: the other ranks of an MPI run would repeat rank 0's). False on errors.
bool prepare_inputs(DistrictInputs& in, const RunOptions& o, bool warnings = true);

// inputs as report.json and the journal state them (and resume compares).
nlohmann::ordered_json inputs_json(const RunOptions& o);

}  // namespace semanticmesh::pipeline
