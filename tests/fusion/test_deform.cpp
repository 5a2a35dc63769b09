#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <string>

#include "semanticmesh/fusion/deform.hpp"

namespace semanticmesh::fusion {
namespace {

// ---- small vector algebra for the expectations ------------------------------------------

Vec3 add(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 scale(const Vec3& a, double s) {
  return {a[0] * s, a[1] * s, a[2] * s};
}
double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
double norm(const Vec3& a) {
  return std::sqrt(dot(a, a));
}
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
Vec3 unit(const Vec3& a) {
  return scale(a, 1.0 / norm(a));
}

Vec3 rotate(const Mat3& r, const Vec3& p) {
  return {r[0] * p[0] + r[1] * p[1] + r[2] * p[2], r[3] * p[0] + r[4] * p[1] + r[5] * p[2],
          r[6] * p[0] + r[7] * p[1] + r[8] * p[2]};
}

Mat3 multiply(const Mat3& a, const Mat3& b) {
  Mat3 c{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        c[i * 3 + j] += a[i * 3 + k] * b[k * 3 + j];
  return c;
}

// Rodrigues from axis and angle, written out independently of minimal_rotation.
Mat3 axis_angle(const Vec3& axis, double angle) {
  const Vec3 k = unit(axis);
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  return {t * k[0] * k[0] + c,        t * k[0] * k[1] - s * k[2], t * k[0] * k[2] + s * k[1],
          t * k[0] * k[1] + s * k[2], t * k[1] * k[1] + c,        t * k[1] * k[2] - s * k[0],
          t * k[0] * k[2] - s * k[1], t * k[1] * k[2] + s * k[0], t * k[2] * k[2] + c};
}

// Largest |RᵀR - I| entry plus |det R - 1|: zero for a rotation.
double rotation_defect(const Mat3& r) {
  const Mat3 rt{r[0], r[3], r[6], r[1], r[4], r[7], r[2], r[5], r[8]};
  const Mat3 p = multiply(rt, r);
  double worst = 0;
  for (int i = 0; i < 9; ++i)
    worst = std::max(worst, std::abs(p[i] - (i % 4 == 0 ? 1.0 : 0.0)));
  const double det = dot({r[0], r[1], r[2]}, cross({r[3], r[4], r[5]}, {r[6], r[7], r[8]}));
  return worst + std::abs(det - 1);
}

// Deterministic noise in [-1, 1] (SplitMix64; std distributions differ between libraries).
double noise(uint64_t i) {
  uint64_t z = i * 0x9E3779B97F4A7C15ull + 0x6A09E667F3BCC909ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ull << 52) - 1.0;
}

// ---- a window-like component ------------------------------------------------------------
// Rim rectangle 1.0 × 1.4 at z = 0 (rim spacing 0.1), a vertical step up to a frame at
// z = 0.05, the frame's flat top inset by 0.08, a vertical reveal down to the recessed
// inner rectangle at z = -0.12, closed by a fan. Four rings of kRing vertices and a centre;
// every wall meets its neighbours at right angles, as library components do.
constexpr int kNx = 10, kNy = 14, kRing = 2 * (kNx + kNy);
constexpr int kRings = 4;
constexpr double kDepth = 0.12;
const int32_t kCentre = kRings * kRing;

Vec3 ring_point(int k, double ax, double ay, double z) {
  const double dx = 2 * ax / kNx, dy = 2 * ay / kNy;
  if (k < kNx) return {-ax + k * dx, -ay, z};
  k -= kNx;
  if (k < kNy) return {ax, -ay + k * dy, z};
  k -= kNy;
  if (k < kNx) return {ax - k * dx, ay, z};
  k -= kNx;
  return {-ax, ay - k * dy, z};
}

int32_t ring_vertex(int ring, int k) {
  return ring * kRing + (k % kRing);
}

DeformInput window_component() {
  DeformInput in;
  const double half[kRings][2] = {{0.5, 0.7}, {0.5, 0.7}, {0.42, 0.62}, {0.42, 0.62}};
  const double z[kRings] = {0.0, 0.05, 0.05, -kDepth};
  for (int r = 0; r < kRings; ++r)
    for (int k = 0; k < kRing; ++k)
      in.rest.push_back(ring_point(k, half[r][0], half[r][1], z[r]));
  in.rest.push_back({0, 0, -kDepth});
  for (int r = 0; r + 1 < kRings; ++r) {
    for (int k = 0; k < kRing; ++k) {
      const int32_t a = ring_vertex(r, k), b = ring_vertex(r, k + 1);
      const int32_t c = ring_vertex(r + 1, k + 1), d = ring_vertex(r + 1, k);
      in.triangles.push_back({a, b, c});
      in.triangles.push_back({a, c, d});
    }
  }
  for (int k = 0; k < kRing; ++k)
    in.triangles.push_back({ring_vertex(kRings - 1, k), ring_vertex(kRings - 1, k + 1), kCentre});
  for (int k = 0; k < kRing; ++k)
    in.rim.push_back(ring_vertex(0, k));
  return in;
}

// The recessed inner rectangle: the last ring and the fan's centre.
std::vector<int32_t> inner_vertices() {
  std::vector<int32_t> ids;
  for (int k = 0; k < kRing; ++k)
    ids.push_back(ring_vertex(kRings - 1, k));
  ids.push_back(kCentre);
  return ids;
}

void expect_rim_exact(const DeformInput& in, const DeformResult& out) {
  ASSERT_EQ(out.positions.size(), in.rest.size());
  for (size_t k = 0; k < in.rim.size(); ++k) {
    EXPECT_EQ(out.positions[in.rim[k]], in.rim_target[k]) << "rim vertex " << k;
  }
}

DeformResult deform_ok(const DeformInput& in) {
  Result<DeformResult> r = deform_component(in);
  EXPECT_TRUE(r.ok());
  for (const Diagnostic& d : r.diagnostics)
    ADD_FAILURE() << format(d);
  if (!r.ok()) return {};
  expect_rim_exact(in, *r);
  return *r;
}

// Best-fit plane by Newell's normal of the inner ring: max - min of the signed distances.
double planarity(const std::vector<Vec3>& p, const std::vector<int32_t>& ring_and_centre) {
  Vec3 n{0, 0, 0}, c{0, 0, 0};
  const size_t ring = ring_and_centre.size() - 1;
  for (size_t i = 0; i < ring; ++i) {
    const Vec3& a = p[ring_and_centre[i]];
    const Vec3& b = p[ring_and_centre[(i + 1) % ring]];
    n = add(n, cross(a, b));
  }
  n = unit(n);
  for (int32_t v : ring_and_centre)
    c = add(c, p[v]);
  c = scale(c, 1.0 / static_cast<double>(ring_and_centre.size()));
  double lo = std::numeric_limits<double>::max(), hi = -lo;
  for (int32_t v : ring_and_centre) {
    const double d = dot(sub(p[v], c), n);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  return hi - lo;
}

bool mentions(const Diagnostics& d, const std::string& text) {
  return std::any_of(d.begin(), d.end(), [&](const Diagnostic& x) {
    return x.message.find(text) != std::string::npos;
  });
}

// ---- rigid motion ----------------------------------------------------------------------

const Mat3 kR0 = axis_angle({1, 2, 3}, 0.7);
const Vec3 kT0{10, -3, 2.5};

DeformInput rigidly_moved() {
  DeformInput in = window_component();
  for (int32_t v : in.rim)
    in.rim_target.push_back(add(rotate(kR0, in.rest[v]), kT0));
  return in;
}

void expect_rigid(const DeformInput& in, const DeformResult& out) {
  ASSERT_EQ(out.positions.size(), in.rest.size());
  for (size_t v = 0; v < in.rest.size(); ++v) {
    const Vec3 want = add(rotate(kR0, in.rest[v]), kT0);
    EXPECT_LT(norm(sub(out.positions[v], want)), 1e-9) << "vertex " << v;
  }
  EXPECT_NEAR(out.max_rotation_deg, 0.7 * 180 / std::numbers::pi, 1e-6);
}

TEST(Deform, ComponentFramesReproduceARigidMotion) {
  const DeformInput in = rigidly_moved();
  expect_rigid(in, deform_ok(in));
}

TEST(Deform, SurfaceFramesReproduceARigidMotion) {
  DeformInput in = rigidly_moved();
  in.rim_rotation.assign(in.rim.size(), kR0);
  expect_rigid(in, deform_ok(in));
}

TEST(Deform, RestTargetsGiveTheRestShape) {
  DeformInput in = window_component();
  for (int32_t v : in.rim)
    in.rim_target.push_back(in.rest[v]);
  const DeformResult out = deform_ok(in);
  for (size_t v = 0; v < in.rest.size(); ++v)
    EXPECT_LT(norm(sub(out.positions[v], in.rest[v])), 1e-12) << "vertex " << v;
  EXPECT_LT(out.max_rotation_deg, 1e-6);
}

// ---- bending onto a curved façade ---------------------------------------------------------
// The rim is wrapped onto a vertical cylinder of radius 5 whose surface passes through the
// origin with normal +z there: x is the arc length, the axis is x = 0, z = -5.
constexpr double kRadius = 5;

Vec3 wrap(const Vec3& p) {
  const double a = p[0] / kRadius;
  return {kRadius * std::sin(a), p[1], kRadius * std::cos(a) - kRadius};
}
Vec3 cylinder_normal(const Vec3& wrapped) {
  return unit({wrapped[0], 0, wrapped[2] + kRadius});
}
// Depth below the cylinder surface, measured along its normal (the radial direction).
double depth_below_cylinder(const Vec3& p) {
  return kRadius - std::hypot(p[0], p[2] + kRadius);
}

struct BendStats {
  double worst = 0;  // max |depth - rest depth| over the inner vertices
  double mean = 0;   // mean of the same
};

BendStats bend(bool surface_frames) {
  DeformInput in = window_component();
  for (int32_t v : in.rim) {
    in.rim_target.push_back(wrap(in.rest[v]));
    if (surface_frames)
      in.rim_rotation.push_back(minimal_rotation({0, 0, 1}, cylinder_normal(in.rim_target.back())));
  }
  const DeformResult out = deform_ok(in);
  BendStats s;
  if (out.positions.empty()) return s;
  const std::vector<int32_t> inner = inner_vertices();
  for (int32_t v : inner) {
    const double e = std::abs(depth_below_cylinder(out.positions[v]) - kDepth);
    s.worst = std::max(s.worst, e);
    s.mean += e / static_cast<double>(inner.size());
  }
  return s;
}

TEST(Deform, BendingOntoACylinderKeepsTheRecessDepth) {
  const BendStats surface = bend(true), component = bend(false);
  std::printf(
      "cylinder r=5, rest depth 0.12: |depth error| surface frames max %.5f mean %.5f; "
      "component frames max %.5f mean %.5f\n",
      surface.worst, surface.mean, component.worst, component.mean);
  // Measured: surface max 0.0053 mean 0.0017, component max 0.0186 mean 0.0053 (the sagitta
  // of the 1 m wide rim on r = 5 is 0.025). With one frame the interior is the rest shape
  // plus a membrane of the rim's displacement, which cuts the arc's chord and stands the
  // middle of the recess too deep; edges rotated by varying frames put the curvature back.
  EXPECT_LT(surface.worst, 0.008);
  EXPECT_LT(surface.mean, 0.003);
  EXPECT_LT(surface.worst, 0.5 * component.worst);
  EXPECT_LT(surface.mean, 0.5 * component.mean);
}

// ---- a noisy façade -------------------------------------------------------------------------
// The rim's targets are the rigid pose plus up to ±2 cm along the façade normal; surface
// frames come from normals estimated on the noisy rim itself (tangent along the loop ×
// direction to the rim's centre), which is what a noisy photogrammetric façade offers.

struct NoiseStats {
  double planarity = 0;  // of the inner rectangle (rest: 0)
  double rms = 0;        // of the interior's offset from the noise-free rigid pose
};

NoiseStats noisy(bool surface_frames, uint64_t seed) {
  DeformInput in = rigidly_moved();
  const Vec3 n0 = rotate(kR0, {0, 0, 1});
  for (size_t k = 0; k < in.rim.size(); ++k)
    in.rim_target[k] = add(in.rim_target[k], scale(n0, 0.02 * noise(seed * 1000 + k)));
  if (surface_frames) {
    Vec3 centre{0, 0, 0};
    for (const Vec3& q : in.rim_target)
      centre = add(centre, q);
    centre = scale(centre, 1.0 / static_cast<double>(in.rim.size()));
    const size_t m = in.rim.size();
    for (size_t k = 0; k < m; ++k) {
      const Vec3 tangent = sub(in.rim_target[(k + 1) % m], in.rim_target[(k + m - 1) % m]);
      const Vec3 normal = unit(cross(tangent, sub(centre, in.rim_target[k])));
      in.rim_rotation.push_back(multiply(minimal_rotation(n0, normal), kR0));
    }
  }
  const DeformResult out = deform_ok(in);
  NoiseStats s;
  if (out.positions.empty()) return s;
  s.planarity = planarity(out.positions, inner_vertices());
  size_t count = 0;
  for (size_t v = 0; v < in.rest.size(); ++v) {
    if (v < static_cast<size_t>(kRing)) continue;  // the rim (ring 0)
    const Vec3 rigid = add(rotate(kR0, in.rest[v]), kT0);
    s.rms += dot(sub(out.positions[v], rigid), sub(out.positions[v], rigid));
    ++count;
  }
  s.rms = std::sqrt(s.rms / static_cast<double>(count));
  return s;
}

TEST(Deform, ComponentFramesKeepTheShapeOnANoisyFacade) {
  // Over eight noise draws (measured: component planarity 0.51-0.59 of surface, 0.0024 to
  // 0.0073; interior rms 0.79-0.87 of surface). The interior follows the noisy rim either
  // way (a membrane); noisy frames bend it further.
  NoiseStats sum_surface, sum_component;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    const NoiseStats surface = noisy(true, seed), component = noisy(false, seed);
    EXPECT_LT(component.planarity, 0.01) << "seed " << seed;
    EXPECT_LT(component.planarity, 0.75 * surface.planarity) << "seed " << seed;
    EXPECT_LT(component.rms, 0.95 * surface.rms) << "seed " << seed;
    sum_surface.planarity += surface.planarity / 8;
    sum_surface.rms += surface.rms / 8;
    sum_component.planarity += component.planarity / 8;
    sum_component.rms += component.rms / 8;
  }
  std::printf(
      "rim noise ±0.02 along the normal, mean of 8 draws: inner planarity surface %.5f "
      "component %.5f; interior rms offset surface %.5f component %.5f\n",
      sum_surface.planarity, sum_component.planarity, sum_surface.rms, sum_component.rms);
}

// ---- bad input ---------------------------------------------------------------------------------

void expect_error(const DeformInput& in, const std::string& text) {
  const Result<DeformResult> r = deform_component(in);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(r.diagnostics.has_errors());
  EXPECT_TRUE(mentions(r.diagnostics, text)) << "expected a diagnostic mentioning '" << text << "'";
}

TEST(Deform, BadInputIsADiagnostic) {
  const DeformInput good = rigidly_moved();
  ASSERT_TRUE(deform_component(good).ok());

  DeformInput in = good;
  in.rim_target.pop_back();
  expect_error(in, "rim_target has");
  in = good;
  in.rim_rotation.assign(3, kR0);
  expect_error(in, "rim_rotation has");
  in = good;
  in.rim[5] = static_cast<int32_t>(in.rest.size());
  expect_error(in, "out of range");
  in = good;
  in.rim[5] = -1;
  expect_error(in, "out of range");
  in = good;
  in.rim[5] = in.rim[4];
  expect_error(in, "twice on the rim");
  in = good;
  in.triangles[7][1] = 100000;
  expect_error(in, "out of range");
  in = good;
  in.rim_target[3][1] = std::numeric_limits<double>::quiet_NaN();
  expect_error(in, "not finite");
  in = good;
  in.rest[kCentre][2] = std::numeric_limits<double>::infinity();
  expect_error(in, "not finite");
  in = good;
  in.rim_rotation.assign(in.rim.size(), kR0);
  in.rim_rotation[2][0] = 2.0;
  expect_error(in, "not a rotation");
  in = good;
  in.rim.resize(2);
  in.rim_target.resize(2);
  expect_error(in, "fewer than 3");
  expect_error(DeformInput{}, "empty component");
}

TEST(Deform, InteriorUnconnectedToTheRimIsAnError) {
  DeformInput in = rigidly_moved();
  const int32_t base = static_cast<int32_t>(in.rest.size());
  in.rest.push_back({2, 0, 0});  // an island triangle, touching nothing
  in.rest.push_back({3, 0, 0});
  in.rest.push_back({2, 1, 0});
  in.triangles.push_back({base, base + 1, base + 2});
  expect_error(in, "not connected to the rim");
  in = rigidly_moved();
  in.rest.push_back({2, 0, 0});  // a vertex no triangle uses
  expect_error(in, "not connected to the rim");
}

TEST(Deform, CollinearRimHasNoComponentRotation) {
  DeformInput in;
  in.rest = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
  in.triangles = {{0, 1, 3}, {1, 2, 3}};
  in.rim = {0, 1, 2};
  in.rim_target = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  expect_error(in, "degenerate");
  in.rim_rotation.assign(3, axis_angle({0, 0, 1}, 0.0));  // surface frames need no fit
  EXPECT_TRUE(deform_component(in).ok());
}

// ---- minimal_rotation ------------------------------------------------------------------------

TEST(MinimalRotation, TakesAToBAboutTheirNormal) {
  const Vec3 a = unit({1, 2, 3}), b = unit({-2, 0.5, 1});
  const Mat3 r = minimal_rotation(a, b);
  EXPECT_LT(rotation_defect(r), 1e-14);
  EXPECT_LT(norm(sub(rotate(r, a), b)), 1e-15);
  const Vec3 axis = cross(a, b);
  EXPECT_LT(norm(sub(rotate(r, axis), axis)), 1e-15);
  EXPECT_NEAR(r[0] + r[4] + r[8], 1 + 2 * dot(a, b), 1e-15);  // angle = acos(a·b)

  const Mat3 quarter = minimal_rotation({1, 0, 0}, {0, 1, 0});
  const Mat3 want = axis_angle({0, 0, 1}, std::numbers::pi / 2);
  for (int i = 0; i < 9; ++i)
    EXPECT_NEAR(quarter[i], want[i], 1e-15);
}

TEST(MinimalRotation, EqualIsIdentity) {
  const Mat3 identity{1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(minimal_rotation({0, 0, 1}, {0, 0, 1}), identity);
  const Vec3 a = unit({0.3, -0.4, 0.8});
  EXPECT_EQ(minimal_rotation(a, a), identity);
}

TEST(MinimalRotation, OppositeIsAHalfTurnAboutANormalAxis) {
  for (const Vec3& a : {Vec3{0, 0, 1}, Vec3{1, 0, 0}, unit({1, 1, 1}), unit({-0.2, 0.9, 0.1})}) {
    const Mat3 r = minimal_rotation(a, scale(a, -1));
    EXPECT_LT(rotation_defect(r), 1e-14);
    EXPECT_LT(norm(add(rotate(r, a), a)), 1e-15);
    EXPECT_NEAR(r[0] + r[4] + r[8], -1.0, 1e-15);  // trace -1: a half turn
  }
}

}  // namespace
}  // namespace semanticmesh::fusion
