#include "photogrammetric_sizing.hpp"

#include <algorithm>
#include <cmath>

namespace semanticmesh::synth::detail {
namespace {

// Edge length gained per metre away from a dense region: from centimetres to a metre
// within about a metre, as a reconstruction thins out away from detail.
constexpr double kGrade = 1.0;
constexpr double kRootCell = 2.0;  // quadtree roots: at most this size, metres

double gap(double a0, double a1, double b0, double b1) {
  return std::max({0.0, b0 - a1, a0 - b1});
}

void subdivide(const std::vector<WallOpening>& openings, const WallDomain& wall, double s0,
               double s1, double z0, double z1, Rng& rng, std::vector<Point2>& out) {
  const double size = target_edge(openings, wall, s0, s1, z0, z1);
  const double w = s1 - s0, h = z1 - z0;
  if (std::max(w, h) > 2 * size) {
    const double sm = (s0 + s1) / 2, zm = (z0 + z1) / 2;
    subdivide(openings, wall, s0, sm, z0, zm, rng, out);
    subdivide(openings, wall, sm, s1, z0, zm, rng, out);
    subdivide(openings, wall, sm, s1, zm, z1, rng, out);
    subdivide(openings, wall, s0, sm, zm, z1, rng, out);
    return;
  }
  // A jittered lattice at about the target spacing. The jitter keeps every point at least
  // a fifth of a lattice step from the cell's sides: no two points coincide, and none
  // touches the outline.
  const int ns = std::max(1, static_cast<int>(std::lround(w / size)));
  const int nz = std::max(1, static_cast<int>(std::lround(h / size)));
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < ns; ++i) {
      const double s = s0 + (i + 0.5 + rng.uniform(-0.3, 0.3)) * w / ns;
      const double z = z0 + (j + 0.5 + rng.uniform(-0.3, 0.3)) * h / nz;
      out.push_back({s, z});
    }
  }
}

}  // namespace

double target_edge(const std::vector<WallOpening>& openings, const WallDomain& wall, double s0,
                   double s1, double z0, double z1) {
  double best = wall.max_edge;
  for (const WallOpening& o : openings) {
    const double d = std::hypot(gap(s0, s1, o.s0, o.s1), gap(z0, z1, o.z0, o.z1));
    if (d > o.margin) {
      best = std::min(best, o.edge + kGrade * (d - o.margin));
      continue;
    }
    // Glass reflects and has no texture: fewer, larger triangles on the recess bottom.
    const double inset = o.reveal + 0.03;
    const bool on_glass = o.recessed && s0 >= o.s0 + inset && s1 <= o.s1 - inset &&
                          z0 >= o.z0 + inset && z1 <= o.z1 - inset;
    best = std::min(best, on_glass ? o.glass_edge : o.edge);
  }
  return best;
}

std::vector<Point2> sample_wall(const std::vector<WallOpening>& openings, const WallDomain& wall,
                                Rng& rng) {
  const double height = wall.eave_z - wall.base_z;
  const int ns = std::max(1, static_cast<int>(std::ceil(wall.length / kRootCell)));
  const int nz = std::max(1, static_cast<int>(std::ceil(height / kRootCell)));
  std::vector<Point2> out;
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < ns; ++i) {
      subdivide(openings, wall, wall.length * i / ns, wall.length * (i + 1) / ns,
                wall.base_z + height * j / nz, wall.base_z + height * (j + 1) / nz, rng, out);
    }
  }
  return out;
}

std::vector<double> row_breaks(const std::vector<WallOpening>& openings, const WallDomain& wall,
                               double z) {
  std::vector<double> b{0.0};
  while (true) {
    const double at = b.back();
    const double step = target_edge(openings, wall, at, at, z, z);
    if (at + 1.5 * step >= wall.length) break;
    b.push_back(at + step);
  }
  b.push_back(wall.length);
  return b;
}

}  // namespace semanticmesh::synth::detail
