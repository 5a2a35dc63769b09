#pragma once
// Building footprints: 2D (multi)polygons with an id, as GIS layers give them.

#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/frame.hpp"

namespace semanticmesh {

using Point2 = std::array<double, 2>;
using Ring = std::vector<Point2>;  // open ring: the last point is not the first repeated

struct FootprintPolygon {
  Ring outer;               // counter-clockwise
  std::vector<Ring> holes;  // clockwise (courtyards)
  bool operator==(const FootprintPolygon&) const = default;
};

struct Footprint {
  std::string id;
  std::vector<FootprintPolygon> polygons;                    // a multipolygon; usually one
  double height = std::numeric_limits<double>::quiet_NaN();  // metres, NaN when unknown
  std::string facade_kind;  // "planar", "curved", "noisy" (synthetic data), or empty
};

// A feature of a footprint file that could not be used, kept so that a report can say
// why a building is missing.
struct SkippedFootprint {
  std::string id;      // empty when the feature has none
  std::string reason;  // why it was left out
};

struct FootprintSet {
  std::optional<Crs> crs;
  std::vector<Footprint> footprints;
  std::vector<SkippedFootprint> skipped;  // in file order
};

double signed_area(const Ring& ring);  // positive when counter-clockwise
// Even-odd test: whether p is inside the ring (points on an edge may go either way).
bool ring_contains(const Ring& ring, const Point2& p);

}  // namespace semanticmesh
