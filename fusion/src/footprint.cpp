#include "footprint.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "plane2d.hpp"
#include "semanticmesh/core/vec_math.hpp"

namespace semanticmesh::fusion::detail {
namespace {

double nearest_squared(const std::vector<Vec2>& rim, const Vec2& q) {
  double d2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < rim.size(); ++k)
    d2 = std::min(d2, segment_distance_squared(q, rim[k], rim[(k + 1) % rim.size()]));
  return d2;
}

}  // namespace

RimIndex::RimIndex(const std::vector<Vec2>& rim, const Vec2& lo, const Vec2& hi, double pad) {
  if (rim.size() < 2) return;
  origin_ = {lo[0] - pad, lo[1] - pad};
  const double wx = hi[0] - lo[0] + 2 * pad, wy = hi[1] - lo[1] + 2 * pad;
  // About 24 x 24 cells on a square rim; an elongated one (a cornice) gets square cells
  // along it, at most 256 a side.
  cell_ = std::max({std::sqrt(wx * wy) / 24, wx / 256, wy / 256, 1e-9});
  nx_ = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(wx / cell_)));
  ny_ = std::max<int64_t>(1, static_cast<int64_t>(std::ceil(wy / cell_)));
  const double half_diagonal = 0.5 * std::sqrt(2.0) * cell_;
  // Rounding in the bound below must never drop the nearest segment.
  const double slack = 1e-9 * (cell_ + std::max(wx, wy));
  first_.reserve(static_cast<size_t>(nx_ * ny_ + 1));
  first_.push_back(0);
  std::vector<double> d(rim.size());
  for (int64_t iy = 0; iy < ny_; ++iy) {
    for (int64_t ix = 0; ix < nx_; ++ix) {
      const Vec2 c{origin_[0] + (static_cast<double>(ix) + 0.5) * cell_,
                   origin_[1] + (static_cast<double>(iy) + 0.5) * cell_};
      double nearest = std::numeric_limits<double>::infinity();
      for (size_t k = 0; k < rim.size(); ++k) {
        d[k] = std::sqrt(segment_distance_squared(c, rim[k], rim[(k + 1) % rim.size()]));
        nearest = std::min(nearest, d[k]);
      }
      // A point p of the cell is within half a diagonal of c: its nearest segment is
      // within nearest + half_diagonal of p, so within nearest + 2 half_diagonal of c.
      const double keep = nearest + 2 * half_diagonal + slack;
      for (size_t k = 0; k < rim.size(); ++k) {
        if (d[k] <= keep) segments_.push_back(static_cast<int32_t>(k));
      }
      first_.push_back(static_cast<int32_t>(segments_.size()));
      side_.push_back(nearest > half_diagonal + slack ? (ring_contains(rim, c) ? -1 : 1) : 0);
    }
  }
}

bool RimIndex::signed_distance(const std::vector<Vec2>& rim, const Vec2& q, double& out) const {
  const double fx = std::floor((q[0] - origin_[0]) / cell_),
               fy = std::floor((q[1] - origin_[1]) / cell_);
  if (!(fx >= 0 && fy >= 0 && fx < static_cast<double>(nx_) && fy < static_cast<double>(ny_)))
    return false;
  const auto c = static_cast<size_t>(static_cast<int64_t>(fy) * nx_ + static_cast<int64_t>(fx));
  double d2 = std::numeric_limits<double>::infinity();
  for (int32_t i = first_[c]; i < first_[c + 1]; ++i) {
    const auto k = static_cast<size_t>(segments_[i]);
    d2 = std::min(d2, segment_distance_squared(q, rim[k], rim[(k + 1) % rim.size()]));
  }
  const double d = std::sqrt(d2);
  const bool inside = side_[c] == 0 ? ring_contains(rim, q) : side_[c] < 0;
  out = inside ? -d : d;
  return true;
}

Vec2 Footprint::project(const Vec3& p) const {
  const Vec3 d = sub(p, origin);
  return {dot(d, x), dot(d, y)};
}

double Footprint::depth(const Vec3& p) const {
  return dot(sub(p, origin), normal);
}

double Footprint::signed_distance(const Vec3& p, double exact_within) const {
  const Vec2 q = project(p);
  const double dx = std::max({lo[0] - exact_within - q[0], 0.0, q[0] - hi[0] - exact_within});
  const double dy = std::max({lo[1] - exact_within - q[1], 0.0, q[1] - hi[1] - exact_within});
  if (dx > 0 || dy > 0) return std::hypot(dx, dy) + exact_within;
  if (double indexed = 0; index && index->signed_distance(rim, q, indexed)) return indexed;
  const double d = std::sqrt(nearest_squared(rim, q));
  return ring_contains(rim, q) ? -d : d;
}

Footprint make_footprint(const std::vector<Vec3>& rim3d, const Vec3& centre, const Vec3& right,
                         const Vec3& plane_origin, const Vec3& plane_normal, double extent_back) {
  Footprint fp;
  fp.normal = plane_normal;
  fp.origin = sub(centre, scale(plane_normal, dot(sub(centre, plane_origin), plane_normal)));
  Vec3 x = sub(right, scale(plane_normal, dot(right, plane_normal)));
  fp.x = norm(x) > 1e-12 ? normalized(x) : Vec3{1, 0, 0};
  fp.y = semanticmesh::cross(fp.normal, fp.x);
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (const Vec3& p : rim3d) {
    fp.rim.push_back(fp.project(p));
    lo_x = std::min(lo_x, fp.rim.back()[0]);
    hi_x = std::max(hi_x, fp.rim.back()[0]);
    lo_y = std::min(lo_y, fp.rim.back()[1]);
    hi_y = std::max(hi_y, fp.rim.back()[1]);
  }
  fp.min_size = std::max(0.0, std::min(hi_x - lo_x, hi_y - lo_y));
  fp.lo = {lo_x, lo_y};
  fp.hi = {hi_x, hi_y};
  // Behind the wall: half the component's smaller side, or its own reach and a margin if
  // it reaches farther (a recess deeper than that is a room behind a window, not a
  // dent). In front: half its smaller side, whatever the component's reach - a bulge or a
  // spike is that close; a wall across a courtyard that a balcony's slab would reach is
  // no part of the façade under it, and the collision check answers for it.
  const double half = 0.5 * fp.min_size;
  fp.back = std::max(half, extent_back + 0.25 * fp.min_size);
  fp.front = half;
  // Queries come from the ring a quarter of the smaller side wide and from what lies
  // inside; farther ones take the full loop.
  fp.index = std::make_shared<const RimIndex>(fp.rim, fp.lo, fp.hi, half);
  return fp;
}

double under_margin(const Footprint& fp) {
  return fp.min_size / 30;
}

bool under_footprint(const Footprint& fp, const Vec3& a, const Vec3& b, const Vec3& c,
                     double margin) {
  for (const Vec3* p : {&a, &b, &c}) {
    const double d = fp.depth(*p);
    if (d < -fp.back || d > fp.front) return false;
    if (fp.signed_distance(*p) > -margin) return false;
  }
  return true;
}

bool meets_rim(const Footprint& fp, const std::array<Vec3, 3>& corners, double band) {
  bool in = false, out = false;
  std::array<Vec2, 3> t{};
  for (int k = 0; k < 3; ++k) {
    const double d = fp.depth(corners[k]);
    if (d < -fp.back || d > fp.front) return false;
    const double s = fp.signed_distance(corners[k], band);
    if (std::abs(s) <= band) return true;
    (s < 0 ? in : out) = true;
    t[k] = fp.project(corners[k]);
  }
  if (in && out) return true;
  // All corners far outside: the rim may still pass through a large triangle, unless the
  // triangle's box misses the rim's.
  const auto [lo, hi] = bounds({t[0], t[1], t[2]});
  if (hi[0] < fp.lo[0] || hi[1] < fp.lo[1] || lo[0] > fp.hi[0] || lo[1] > fp.hi[1]) return false;
  for (size_t k = 0; k < fp.rim.size(); ++k) {
    const Vec2 &p = fp.rim[k], &q = fp.rim[(k + 1) % fp.rim.size()];
    for (int i = 0; i < 3; ++i) {
      if (segments_cross(p, q, t[i], t[(i + 1) % 3])) return true;
    }
  }
  const auto b = barycentric(fp.rim[0], t[0], t[1], t[2]);
  return b[0] >= 0 && b[1] >= 0 && b[2] >= 0;
}

}  // namespace semanticmesh::fusion::detail
