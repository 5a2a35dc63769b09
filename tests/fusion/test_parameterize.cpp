#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <numbers>
#include <utility>
#include <vector>

#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/parameterize.hpp"

namespace semanticmesh::fusion {
namespace {

using Paths = ParameterizeOptions::Paths;
constexpr double kPi = std::numbers::pi;

// SplitMix64: the same numbers on every platform (std distributions are not specified).
class Random {
 public:
  explicit Random(uint64_t seed) : state_(seed) {}
  double uniform() {  // [0, 1)
    uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
  double gaussian() {  // Box-Muller
    const double a = 1.0 - uniform(), b = uniform();
    return std::sqrt(-2.0 * std::log(a)) * std::cos(2.0 * kPi * b);
  }

 private:
  uint64_t state_;
};

double dist2d(const Vec2& a, const Vec2& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}
double signed_area(const Vec2& a, const Vec2& b, const Vec2& c) {
  return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}

// An nx × ny grid of spacing 1 with every vertex but `fixed` ones jittered in its plane
// by up to ±0.2 and each quad split along a random diagonal (still counter-clockwise).
// Local 2D coordinates in `local`, the mesh in `patch` with z = 0.
PatchGeometry jittered_grid(int nx, int ny, Random& rng, const std::vector<int32_t>& fixed,
                            std::vector<Vec2>& local) {
  PatchGeometry patch;
  auto id = [nx](int i, int j) { return static_cast<int32_t>(j * (nx + 1) + i); };
  for (int j = 0; j <= ny; ++j) {
    for (int i = 0; i <= nx; ++i) {
      Vec2 q{static_cast<double>(i), static_cast<double>(j)};
      if (std::find(fixed.begin(), fixed.end(), id(i, j)) == fixed.end()) {
        q[0] += 0.4 * (rng.uniform() - 0.5);
        q[1] += 0.4 * (rng.uniform() - 0.5);
      }
      local.push_back(q);
      patch.positions.push_back({q[0], q[1], 0.0});
    }
  }
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (rng.uniform() < 0.5) {
        patch.triangles.push_back({a, b, c});
        patch.triangles.push_back({a, c, d});
      } else {
        patch.triangles.push_back({a, b, d});
        patch.triangles.push_back({b, c, d});
      }
    }
  }
  return patch;
}

// The sub-patch of the faces whose three vertices pass `keep`, with local ids (only
// vertices of kept faces); `old_id` maps back. The seed is renumbered too.
PatchGeometry sub_patch(const PatchGeometry& full, const std::function<bool(int32_t)>& keep,
                        std::vector<int32_t>& old_id) {
  PatchGeometry patch;
  patch.x_axis = full.x_axis;
  std::vector<int32_t> new_id(full.positions.size(), kNone);
  for (const Tri& t : full.triangles) {
    if (!keep(t[0]) || !keep(t[1]) || !keep(t[2])) continue;
    Tri nt{};
    for (int c = 0; c < 3; ++c) {
      if (new_id[t[c]] == kNone) {
        new_id[t[c]] = static_cast<int32_t>(patch.positions.size());
        patch.positions.push_back(full.positions[t[c]]);
        old_id.push_back(t[c]);
      }
      nt[c] = new_id[t[c]];
    }
    patch.triangles.push_back(nt);
  }
  patch.seed = new_id[full.seed];
  return patch;
}

TEST(Parameterize, PlaneIsAnIsometryInAnyPosition) {
  Random rng(7);
  const int nx = 14, ny = 12;
  const int32_t seed = 6 * (nx + 1) + 5, on_x = 6 * (nx + 1) + 9;  // 4 to the right
  std::vector<Vec2> local;
  PatchGeometry patch = jittered_grid(nx, ny, rng, {seed, on_x}, local);
  // An orthonormal basis of an arbitrary plane, its normal, and an offset far from 0.
  const double a = 0.7, b = -1.1, c = 0.4;
  const Vec3 e1{std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)};
  Vec3 e2 = cross(Vec3{std::cos(c), std::sin(c), 0.3}, e1);
  e2 = {e2[0] / norm(e2), e2[1] / norm(e2), e2[2] / norm(e2)};
  const Vec3 n = cross(e1, e2);
  const Vec3 origin{1234.5, -678.25, 91.0};
  for (size_t v = 0; v < local.size(); ++v) {
    for (int d = 0; d < 3; ++d)
      patch.positions[v][d] = origin[d] + local[v][0] * e1[d] + local[v][1] * e2[d];
  }
  patch.seed = seed;
  // Off the tangent plane on purpose: only its projection (e1) may count.
  patch.x_axis = {e1[0] + 0.5 * n[0], e1[1] + 0.5 * n[1], e1[2] + 0.5 * n[2]};

  for (const Paths paths : {Paths::MultiPath, Paths::ShortestPath}) {
    ParameterizeOptions opt;
    opt.paths = paths;
    const std::vector<Vec2> u = parameterize_geodesic_vectors(patch, opt);
    ASSERT_EQ(u.size(), patch.positions.size());
    double worst = 0.0;
    for (size_t i = 0; i < u.size(); ++i) {
      for (size_t j = i + 1; j < u.size(); ++j) {
        const double d3 = norm(sub(patch.positions[i], patch.positions[j]));
        worst = std::max(worst, std::abs(dist2d(u[i], u[j]) - d3) / d3);
      }
    }
    std::printf("plane (%s): worst relative distance error %.3g\n",
                paths == Paths::MultiPath ? "multi-path" : "shortest path", worst);
    EXPECT_LT(worst, 1e-9);
    // The frame itself: u = (p - p_seed) in (e1, e2), so x_axis and n × x are respected.
    for (size_t v = 0; v < u.size(); ++v) {
      const Vec3 d = sub(patch.positions[v], patch.positions[seed]);
      EXPECT_NEAR(u[v][0], dot(d, e1), 1e-9);
      EXPECT_NEAR(u[v][1], dot(d, e2), 1e-9);
    }
    EXPECT_NEAR(u[on_x][0], 4.0, 1e-12);
    EXPECT_NEAR(u[on_x][1], 0.0, 1e-12);
    for (const Tri& t : patch.triangles)
      EXPECT_GT(signed_area(u[t[0]], u[t[1]], u[t[2]]), 0.0);
  }

  // Reversed faces flip the seed normal, hence y = n × x: a mirror image, and the
  // reversed triangles are again counter-clockwise in 2D.
  const std::vector<Vec2> u = parameterize_geodesic_vectors(patch);
  PatchGeometry flipped = patch;
  for (Tri& t : flipped.triangles)
    std::swap(t[1], t[2]);
  const std::vector<Vec2> uf = parameterize_geodesic_vectors(flipped);
  for (size_t v = 0; v < u.size(); ++v) {
    EXPECT_NEAR(uf[v][0], u[v][0], 1e-9);
    EXPECT_NEAR(uf[v][1], -u[v][1], 1e-9);
  }
  for (const Tri& t : flipped.triangles)
    EXPECT_GT(signed_area(uf[t[0]], uf[t[1]], uf[t[2]]), 0.0);
}

// A cylinder strip of radius r around the z axis, outward faces: `around` segments over
// the angles [-span/2, span/2], `rows` rows of height `dz` centred on z = 0. Vertex
// (i, j) has angle[i], z[j]; the seed is at angle 0, z 0; x_axis is the +angle tangent.
struct Cylinder {
  PatchGeometry patch;
  std::vector<double> angle, z;
};

Cylinder cylinder_strip(double r, int around, double span, int rows, double dz) {
  Cylinder cyl;
  auto id = [around](int i, int j) { return static_cast<int32_t>(j * (around + 1) + i); };
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= around; ++i) {
      const double a = span * (static_cast<double>(i) / around - 0.5);
      const double h = dz * (j - rows / 2);
      cyl.angle.push_back(a);
      cyl.z.push_back(h);
      cyl.patch.positions.push_back({r * std::cos(a), r * std::sin(a), h});
    }
  }
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < around; ++i) {
      // (angle, z) is counter-clockwise seen from outside: outward normals.
      const int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      cyl.patch.triangles.push_back({a, b, c});
      cyl.patch.triangles.push_back({a, c, d});
    }
  }
  cyl.patch.seed = id(around / 2, rows / 2);
  cyl.patch.x_axis = {0, 1, 0};
  return cyl;
}

// Max distance of u from the exact unrolling (r · angle, z) over the patch of geodesic
// radius `radius` around the seed.
double cylinder_error(const Cylinder& cyl, double r, double radius, Paths paths) {
  std::vector<int32_t> old_id;
  const PatchGeometry patch = sub_patch(
      cyl.patch, [&](int32_t v) { return std::hypot(r * cyl.angle[v], cyl.z[v]) <= radius + 1e-9; },
      old_id);
  ParameterizeOptions opt;
  opt.paths = paths;
  const std::vector<Vec2> u = parameterize_geodesic_vectors(patch, opt);
  double worst = 0.0;
  for (size_t v = 0; v < u.size(); ++v) {
    const int32_t o = old_id[v];
    worst = std::max(worst, std::hypot(u[v][0] - r * cyl.angle[o], u[v][1] - cyl.z[o]));
  }
  return worst;
}

TEST(Parameterize, CylinderUnrollsToArcLengthAndHeight) {
  const double r = 5.0;
  // 1/128 of the circumference per segment (edge h = 0.245), rows of the same height.
  const double h = 2.0 * kPi * r / 128;
  const Cylinder cyl = cylinder_strip(r, 64, kPi, 40, h);
  const double quarter = cylinder_error(cyl, r, r / 4, Paths::MultiPath);
  const double half = cylinder_error(cyl, r, r / 2, Paths::MultiPath);
  const double quarter_sp = cylinder_error(cyl, r, r / 4, Paths::ShortestPath);
  const double half_sp = cylinder_error(cyl, r, r / 2, Paths::ShortestPath);
  // Half the edge length, same strip.
  const Cylinder fine = cylinder_strip(r, 128, kPi, 80, h / 2);
  const double half_fine = cylinder_error(fine, r, r / 2, Paths::MultiPath);
  std::printf(
      "cylinder r=%g h=%.3g: max error at r/4 %.3g (shortest path %.3g), "
      "r/2 %.3g (%.3g); h/2 at r/2 %.3g\n",
      r, h, quarter, quarter_sp, half, half_sp, half_fine);
  // The error is the chord's: an edge spanning angle h/r gets the chord length
  // 2r sin(h/2r) instead of the arc h, short by h^3 / (24 r^2), and about d/h such edges
  // lead to distance d; so d h^2 / (24 r^2) (1.25e-4 at r/4, 2.5e-4 at r/2). Measured:
  // 1.32 times that (diagonal edges), growing linearly with d and with h^2.
  auto chord = [&](double d, double edge) { return d * edge * edge / (24 * r * r); };
  EXPECT_LT(quarter, 1.5 * chord(r / 4, h));
  EXPECT_LT(half, 1.5 * chord(r / 2, h));
  EXPECT_GT(half, 1.6 * quarter);
  EXPECT_LT(half_fine, 0.3 * half);
  EXPECT_LE(half, half_sp);
}

// Mean and max distance of u from `truth` (2D, relative to the seed), raw and after the
// best uniform scale s = sum(u . t) / sum(u . u).
struct ErrorStats {
  double mean = 0, max = 0, scaled_mean = 0, scale = 1;
};

ErrorStats errors(const std::vector<Vec2>& u, const std::vector<Vec2>& truth) {
  ErrorStats e;
  double num = 0, den = 0;
  for (size_t v = 0; v < u.size(); ++v) {
    num += u[v][0] * truth[v][0] + u[v][1] * truth[v][1];
    den += u[v][0] * u[v][0] + u[v][1] * u[v][1];
  }
  e.scale = num / den;
  for (size_t v = 0; v < u.size(); ++v) {
    const double d = dist2d(u[v], truth[v]);
    e.mean += d;
    e.max = std::max(e.max, d);
    e.scaled_mean += dist2d({e.scale * u[v][0], e.scale * u[v][1]}, truth[v]);
  }
  e.mean /= static_cast<double>(u.size());
  e.scaled_mean /= static_cast<double>(u.size());
  return e;
}

TEST(Parameterize, MultiPathAveragesNormalNoise) {
  // Jittered 40 x 40 grids (edges ~1), heights with Gaussian noise of 3% of the edge;
  // the truth is the noise-free grid in its plane, seed at the centre. One mesh is one
  // draw of a random walk (shortest path can be lucky on one), so errors are pooled
  // over eight meshes of fixed seeds.
  ErrorStats mp_sum, sp_sum;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    Random rng(seed);
    std::vector<Vec2> local;
    PatchGeometry patch = jittered_grid(40, 40, rng, {}, local);
    patch.seed = 20 * 41 + 20;
    for (Vec3& p : patch.positions)
      p[2] = 0.03 * rng.gaussian();
    std::vector<Vec2> truth(local.size());
    for (size_t v = 0; v < local.size(); ++v) {
      truth[v] = {local[v][0] - local[patch.seed][0], local[v][1] - local[patch.seed][1]};
    }
    ParameterizeOptions shortest;
    shortest.paths = Paths::ShortestPath;
    const ErrorStats mp = errors(parameterize_geodesic_vectors(patch), truth);
    const ErrorStats sp = errors(parameterize_geodesic_vectors(patch, shortest), truth);
    for (auto [sum, e] : {std::pair{&mp_sum, mp}, std::pair{&sp_sum, sp}}) {
      sum->mean += e.mean / 8;
      sum->max += e.max / 8;
      sum->scaled_mean += e.scaled_mean / 8;
    }
  }
  std::printf(
      "noisy plane (8 meshes): multi-path mean %.4g, max %.4g, after scale %.4g; shortest "
      "path mean %.4g, max %.4g, after scale %.4g\n",
      mp_sum.mean, mp_sum.max, mp_sum.scaled_mean, sp_sum.mean, sp_sum.max, sp_sum.scaled_mean);
  // Every edge keeps its noisy 3D length, longer than in the plane by ~sigma^2 relative:
  // both maps expand by about as much (fitted scales 0.99923-0.99941), a common part of
  // the raw error that no choice of paths removes. What the weighting removes is the
  // error accumulated along paths: compare after the best uniform scale, and the worst
  // vertex. Pooled ratios measured: 0.53 after the scale, 0.61 max, 0.94 raw.
  EXPECT_LT(mp_sum.scaled_mean, 0.7 * sp_sum.scaled_mean);
  EXPECT_LT(mp_sum.max, 0.7 * sp_sum.max);
  EXPECT_LT(mp_sum.mean, sp_sum.mean);
}

TEST(Parameterize, SeedDisconnectedAndSingleTriangle) {
  PatchGeometry patch;
  patch.positions = {{1, 1, 1}, {3, 1, 1}, {1, 2, 1}, {9, 9, 9}, {5, 5, 5}, {6, 5, 5}, {5, 6, 5}};
  patch.triangles = {{0, 1, 2}, {4, 5, 6}};  // vertex 3 isolated, 4-6 another component
  patch.seed = 0;
  const std::vector<Vec2> u = parameterize_geodesic_vectors(patch);
  ASSERT_EQ(u.size(), 7u);
  EXPECT_EQ(u[0][0], 0.0);
  EXPECT_EQ(u[0][1], 0.0);
  EXPECT_NEAR(u[1][0], 2.0, 1e-15);
  EXPECT_NEAR(u[1][1], 0.0, 1e-15);
  EXPECT_NEAR(u[2][0], 0.0, 1e-15);
  EXPECT_NEAR(u[2][1], 1.0, 1e-15);
  for (int v = 3; v < 7; ++v) {
    EXPECT_TRUE(std::isnan(u[v][0]) && std::isnan(u[v][1])) << v;
  }
  // The seed elsewhere in the triangle: x_axis (1, 0, 0) from vertex 1 points away.
  patch.seed = 1;
  const std::vector<Vec2> u1 = parameterize_geodesic_vectors(patch);
  EXPECT_EQ(u1[1][0], 0.0);
  EXPECT_NEAR(u1[0][0], -2.0, 1e-15);
  EXPECT_NEAR(u1[2][0], -2.0, 1e-15);
  EXPECT_NEAR(u1[2][1], 1.0, 1e-15);
  // No seed in the patch: nothing is reachable.
  patch.seed = 8;
  for (const Vec2& c : parameterize_geodesic_vectors(patch))
    EXPECT_TRUE(std::isnan(c[0]));
  // A vertex on degenerate faces only has no normal of its own: it borrows the one of the
  // vertex it is reached from, and lands where it lies in the plane.
  patch.positions.push_back({2, 1.5, 1});
  patch.triangles.push_back({1, 7, 2});
  patch.seed = 0;
  const std::vector<Vec2> u7 = parameterize_geodesic_vectors(patch);
  EXPECT_NEAR(u7[7][0], 1.0, 1e-15);
  EXPECT_NEAR(u7[7][1], 0.5, 1e-15);
  EXPECT_NEAR(u7[2][1], 1.0, 1e-15);
  // An isolated seed maps to the origin and only itself.
  patch.seed = 3;
  const std::vector<Vec2> u3 = parameterize_geodesic_vectors(patch);
  EXPECT_EQ(u3[3][0], 0.0);
  EXPECT_TRUE(std::isnan(u3[0][0]));
}

TEST(Parameterize, VertexNormalsAreAreaWeighted) {
  PatchGeometry patch;
  // Two faces on edge 0-1: a right triangle in z = 0 (area 1/2, normal +z) and one of
  // area 1 in x = 0 (normal +x); vertex 4 is isolated.
  patch.positions = {{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 2}, {7, 7, 7}};
  patch.triangles = {{0, 2, 1}, {0, 1, 3}};
  const std::vector<Vec3> n = vertex_normals(patch);
  ASSERT_EQ(n.size(), 5u);
  const double l = std::sqrt(5.0);  // (2, 0, 1) / sqrt(5): weights 1 (area 1) and 1/2
  EXPECT_NEAR(n[0][0], 2 / l, 1e-15);
  EXPECT_NEAR(n[0][1], 0.0, 1e-15);
  EXPECT_NEAR(n[0][2], 1 / l, 1e-15);
  EXPECT_NEAR(n[2][2], 1.0, 1e-15);
  EXPECT_NEAR(n[3][0], 1.0, 1e-15);
  EXPECT_EQ(n[4], (Vec3{0, 0, 0}));
}

}  // namespace
}  // namespace semanticmesh::fusion
