#pragma once
// The true shape of a wall in plan: a straight segment or a circular arc, parametrised by
// arc length s in [0, length] (internal to synth). The building's footprint polygon only
// approximates arcs; the photogrammetric and reference meshes sample the curve itself.

#include <vector>

#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::synth::detail {

struct WallCurve {
  enum class Kind { Line, Arc } kind = Kind::Line;
  Point2 a{0, 0}, b{0, 0};       // end points (exact; arcs end there too)
  Point2 centre{0, 0};           // Arc
  double radius = 0;             // Arc
  double angle0 = 0, sweep = 0;  // Arc: start angle, signed sweep (radians)
  double length = 0;

  static WallCurve line(Point2 a, Point2 b);
  // From angle0 through sweep (positive = counter-clockwise) on the circle.
  static WallCurve arc(Point2 centre, double radius, double angle0, double sweep);

  Point2 point(double s) const;    // exactly a at s = 0 and b at s = length
  Point2 tangent(double s) const;  // unit, in the direction of increasing s
  // Unit outward normal: to the right of the direction of travel. Rings run
  // counter-clockwise (outer) and clockwise (courtyards), so right is always outside.
  Point2 outward(double s) const;
};

// A closed ring of walls, each ending where the next starts.
using WallRing = std::vector<WallCurve>;

// The footprint polygon of a ring: line ends, and arcs sampled every `arc_step` metres.
Ring footprint_ring(const WallRing& ring, double arc_step = 1.0);

}  // namespace semanticmesh::synth::detail
