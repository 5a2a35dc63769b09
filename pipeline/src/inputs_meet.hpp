#pragma once
// Whether a run's inputs can meet at all (internal to the run). Footprints and tiles whose
// extents do not overlap, or placements none of which lands on a footprint, are what a
// wrong CRS or a missing <SRSOrigin> looks like: an error naming both extents in the tile
// set's CRS, not a run that fuses nothing.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/split.hpp"

namespace semanticmesh::pipeline {

// Nothing when some footprint's box comes within `tolerance` of some scannable tile's extent
// (the split's own test, FootprintIndex::overlapping; all in the frame, origin
// subtracted); else the error, naming `footprints_file`. Tiles marked `unreadable` are
// left out; without any readable tile nothing is said here.
std::optional<Diagnostic> footprints_meet_tiles(const std::vector<tiling::TileExtent>& tiles,
                                                const std::vector<std::string>& unreadable,
                                                const std::vector<Footprint>& footprints,
                                                const tiling::FootprintIndex& index,
                                                const LocalFrame& frame, double tolerance,
                                                const std::string& footprints_file);

// Nothing when some of the readable placements landed on a footprint, or there are none;
// else the error, with the placements' extent (`centres`, in the frame's CRS, origin not
// subtracted) against the footprints'.
std::optional<Diagnostic> placements_meet_footprints(const std::vector<Vec3>& centres,
                                                     size_t assigned,
                                                     const std::vector<Footprint>& footprints,
                                                     const LocalFrame& frame,
                                                     const std::string& placements_file);

}  // namespace semanticmesh::pipeline
