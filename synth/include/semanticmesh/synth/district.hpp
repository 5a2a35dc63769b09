#pragma once
// The synthetic photogrammetric district with exact ground truth (`semanticmesh synth`):
// a ContextCapture-style tile set, footprints, placements, the component library, each
// building's mesh before tiling and its exact reference model. See the README for the
// layout of the output folder. Deterministic: the same options give the same bytes, for
// any number of threads.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/synth/facade_kind.hpp"

namespace semanticmesh::synth {

struct SynthOptions {
  int buildings = 50;                         // number of buildings (one per lot, on a square grid)
  uint64_t seed = 1;                          // everything random derives from it
  double tile_size = 100.0;                   // metres; tiles are square and aligned to the origin
  Crs crs{Crs::Kind::Epsg, 32650, 0, 0, 0, {}};  // the tile set's CRS (projected, metres)
  Vec2 origin{512000.0, 3456000.0};           // SRSOrigin x, y (z = 0)
  std::optional<Crs> footprint_crs;           // write footprints in another CRS (reprojected)
  double bad_placements = 0.0;                // extra deliberately bad placements, as a fraction
  // The kinds buildings may have. Curved is for arc and cylinder walls only, planar and
  // noisy for straight ones, photogrammetric for either; shapes no allowed kind can take
  // are not drawn. The default is the district of before the photogrammetric kind
  // (byte-identical buildings, tiles and placements).
  std::vector<FacadeKind> facade_kinds{FacadeKind::Planar, FacadeKind::Curved, FacadeKind::Noisy};
  int threads = 0;  // 0: all cores
  // Called with a line of progress as each stage ends ("planned 12 buildings on 4 tiles");
  // the library prints nothing itself. Empty: no progress.
  std::function<void(const std::string&)> progress;
};

struct SynthSummary {
  int buildings = 0;
  int tiles = 0;
  size_t tile_faces = 0;
  size_t building_faces = 0;
  size_t reference_faces = 0;
  size_t placements = 0;
  size_t valid_placements = 0;
  size_t bad_placements = 0;
  int buildings_on_several_tiles = 0;
};

// Checks the options (returns errors saying what to change) and writes the district.
Result<SynthSummary> write_district(const std::filesystem::path& out, const SynthOptions& options);

}  // namespace semanticmesh::synth
