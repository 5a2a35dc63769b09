#pragma once
// Footprints in a tile set's frame, and which footprint a point on the ground belongs to.
// Thread safety: a built FootprintIndex is read-only; queries may run concurrently.

#include <memory>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::tiling {

// The footprints reprojected (GDAL/PROJ, or GeographicLib for an ENU frame) to the
// frame's CRS with the frame's origin subtracted, so they share the tiles' coordinates.
// A set with no CRS is taken to be in the frame's CRS already (with a warning). Errors:
// a CRS PROJ does not know, or a point it cannot map (naming the footprint).
Result<FootprintSet> footprints_in_frame(const FootprintSet& set, const LocalFrame& frame);

// Signed distance from p to the polygon's boundary: positive inside (outside every hole),
// negative outside.
double signed_distance(const FootprintPolygon& polygon, const Point2& p);

class FootprintIndex {
 public:
  // `footprints` must outlive the index. An R-tree over their polygons' boxes.
  explicit FootprintIndex(const std::vector<Footprint>& footprints);
  FootprintIndex(FootprintIndex&&) noexcept;
  FootprintIndex& operator=(FootprintIndex&&) noexcept;
  ~FootprintIndex();

  // The footprint p lies in, or within `tolerance` of; where several do (neighbours sharing
  // a wall), the one p is deepest inside; ties go to the lower index. kNone when none.
  int32_t owner(const Point2& p, double tolerance) const;
  // Footprints whose box, grown by `margin`, overlaps the box [lo, hi].
  std::vector<int32_t> overlapping(const Point2& lo, const Point2& hi, double margin) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::tiling
