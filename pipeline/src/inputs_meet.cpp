#include "inputs_meet.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace semanticmesh::pipeline {
namespace {

struct Box {
  double lo[2] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  double hi[2] = {-std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
  bool empty() const { return !(lo[0] <= hi[0]); }
  void add(double x, double y) {
    lo[0] = std::min(lo[0], x);
    lo[1] = std::min(lo[1], y);
    hi[0] = std::max(hi[0], x);
    hi[1] = std::max(hi[1], y);
  }
};

Box box_of(const Footprint& f) {
  Box b;
  for (const FootprintPolygon& p : f.polygons) {
    for (const Point2& q : p.outer)
      b.add(q[0], q[1]);
  }
  return b;
}

// "x 512000.0 .. 512240.5, y 3456000.0 .. 3456180.2": a box in the CRS (origin added).
std::string span(const Box& b, const LocalFrame& frame) {
  char text[160];
  std::snprintf(text, sizeof text, "x %.1f .. %.1f, y %.1f .. %.1f", b.lo[0] + frame.origin[0],
                b.hi[0] + frame.origin[0], b.lo[1] + frame.origin[1], b.hi[1] + frame.origin[1]);
  return text;
}

Box all_footprints(const std::vector<Footprint>& footprints) {
  Box all;
  for (const Footprint& f : footprints) {
    const Box b = box_of(f);
    if (b.empty()) continue;
    all.add(b.lo[0], b.lo[1]);
    all.add(b.hi[0], b.hi[1]);
  }
  return all;
}

}  // namespace

std::optional<Diagnostic> footprints_meet_tiles(const std::vector<tiling::TileExtent>& tiles,
                                                const std::vector<std::string>& unreadable,
                                                const std::vector<Footprint>& footprints,
                                                const tiling::FootprintIndex& index,
                                                const LocalFrame& frame, double tolerance,
                                                const std::string& footprints_file) {
  Box all_tiles;
  for (size_t t = 0; t < tiles.size(); ++t) {
    if (t < unreadable.size() && !unreadable[t].empty()) continue;
    if (!index.overlapping(tiles[t].lo, tiles[t].hi, tolerance).empty()) return {};
    all_tiles.add(tiles[t].lo[0], tiles[t].lo[1]);
    all_tiles.add(tiles[t].hi[0], tiles[t].hi[1]);
  }
  if (all_tiles.empty() || footprints.empty()) return {};
  return Diagnostic{
      Severity::Error, footprints_file, 0,
      "no footprint meets any tile: the footprints span " +
          span(all_footprints(footprints), frame) + ", the tiles " + span(all_tiles, frame) +
          " (in the tile set's CRS, " + to_string(frame.crs) +
          "). A wrong CRS (the footprints' own, or the tiles' --srs / metadata.xml) or a "
          "missing <SRSOrigin> in metadata.xml looks like this; check both, or pass the "
          "footprints of these tiles"};
}

std::optional<Diagnostic> placements_meet_footprints(const std::vector<Vec3>& centres,
                                                     size_t assigned,
                                                     const std::vector<Footprint>& footprints,
                                                     const LocalFrame& frame,
                                                     const std::string& placements_file) {
  if (centres.empty() || assigned > 0) return {};
  Box placed;
  for (const Vec3& c : centres)
    placed.add(c[0] - frame.origin[0], c[1] - frame.origin[1]);
  return Diagnostic{
      Severity::Error, placements_file, 0,
      "none of its " + std::to_string(centres.size()) +
          " placements lands on a footprint: they span " + span(placed, frame) +
          ", the footprints " + span(all_footprints(footprints), frame) +
          " (in the tile set's CRS, " + to_string(frame.crs) +
          "). A wrong CRS for the placements, or `building` ids that name no footprint "
          "(--id-field picks the footprints' id), looks like this"};
}

}  // namespace semanticmesh::pipeline
