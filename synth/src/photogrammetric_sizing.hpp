#pragma once
// Where a `photogrammetric` wall's vertices go (internal to synth): a sizing field over
// the wall's (s, z) domain - 2-5 cm around every component, coarser on the recessed glass,
// growing away from the components up to metre-sized triangles - sampled by a quadtree
// of jittered points, as multi-view stereo meshes are dense where the photos show detail
// and sparse on plain wall.

#include <vector>

#include "random.hpp"
#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::synth::detail {

// A valid component's true box on the wall, in wall coordinates, with how the mesh
// around it is made.
struct WallOpening {
  double s0 = 0, s1 = 0, z0 = 0, z1 = 0;  // the exact box
  bool recessed = false;                  // windows and doors; balconies sit on the wall
  double depth = 0;                       // recess bottom behind the wall, metres
  double reveal = 0;                      // inward width of the sloped reveal
  double blur = 0;                        // outward width of the smooth falloff
  double edge = 0;                        // target edge length around it
  double margin = 0;                      // the dense region reaches this far out of the box
  double glass_edge = 0;                  // target edge length on the recess bottom
};

struct WallDomain {
  double length = 0, base_z = 0, eave_z = 0;
  double max_edge = 3.0;  // the coarsest triangles (arcs need shorter chords)
};

// Target edge length at the box [s0, s1] x [z0, z1]: the smallest anywhere in it.
double target_edge(const std::vector<WallOpening>& openings, const WallDomain& wall, double s0,
                   double s1, double z0, double z1);

// Interior points, strictly inside the domain and clear of its outline, in a spatially
// coherent order (fast incremental triangulation).
std::vector<Point2> sample_wall(const std::vector<WallOpening>& openings, const WallDomain& wall,
                                Rng& rng);

// Breaks along the row at height z from s = 0 to s = length (both included), spaced by the
// target edge there.
std::vector<double> row_breaks(const std::vector<WallOpening>& openings, const WallDomain& wall,
                               double z);

}  // namespace semanticmesh::synth::detail
