#pragma once
// Which faces lie under a component (internal to fusion; CGAL-free). The component
// replaces what lies under it, whatever it is: a recess, a bulge, spikes, holes, floating
// fragments. docs/under_the_component.md gives the definition and its reasons; in short:
// a face is under the component when it lies inside the rim's prism - every corner
// projected along the wall's normal falls inside the rim, shrunk by a margin - and within
// the component's depth envelope in front of and behind the wall. Such faces are removed
// without being judged; only the ring the rim lies in (the strip) must be usable.

#include <cstdint>
#include <memory>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion::detail {

// The rim's signed distance from a few segments: a grid over the rim's box grown by
// `pad` whose cells each keep the segments that can be nearest to a point in them, and
// whether they lie wholly inside or outside the rim. A dense patch asks 10^4 points per
// component, and the full loop over a rim's segments for each was a seventh of the
// fusion's instructions (452 of 3114 M on the 18 dense Sceaux windows). Answers are those of the
// full loop, exactly (the same minimum of the same segment distances).
class RimIndex {
 public:
  RimIndex(const std::vector<Vec2>& rim, const Vec2& lo, const Vec2& hi, double pad);
  // The signed distance of q (negative inside), or false when q is off the grid.
  bool signed_distance(const std::vector<Vec2>& rim, const Vec2& q, double& out) const;

 private:
  Vec2 origin_{0, 0};
  double cell_ = 1;
  int64_t nx_ = 0, ny_ = 0;
  std::vector<int32_t> first_;  // the segments of cell c: segments_[first_[c], first_[c + 1])
  std::vector<int32_t> segments_;
  std::vector<int8_t> side_;  // -1 wholly inside, +1 wholly outside, 0 the rim crosses it
};

struct Footprint {
  Vec3 origin{0, 0, 0};                          // on the wall plane, under the placement's centre
  Vec3 x{1, 0, 0}, y{0, 1, 0}, normal{0, 0, 1};  // x along the component's width
  std::vector<Vec2> rim;                         // the posed rim projected on the plane, in (x, y)
  double min_size = 0;                           // the rim's smaller side
  double back = 0, front = 0;  // the depth envelope, metres behind / in front of the plane

  Vec2 project(const Vec3& p) const;
  double depth(const Vec3& p) const;  // signed, along `normal`
  Vec2 lo{0, 0}, hi{0, 0};            // the rim's bounding box in (x, y)

  // Distance in the plane from p's projection to the rim, negative inside it. Outside
  // the rim's box (grown by `exact_within`) it is the distance to that box instead: a
  // lower bound, which decides every comparison with a smaller threshold just as well
  // and keeps the cost of a far face at four comparisons.
  double signed_distance(const Vec3& p, double exact_within = 0) const;

  std::shared_ptr<const RimIndex> index;  // set by make_footprint; without it, the full loop
};

// The footprint of the posed rim `rim3d` over the plane (origin, normal): `right` is the
// component's width direction; `centre` its centre; `extent_back` how far the posed
// component reaches behind its rim (its reach in front does not widen the envelope: see
// footprint.cpp).
Footprint make_footprint(const std::vector<Vec3>& rim3d, const Vec3& centre, const Vec3& right,
                         const Vec3& plane_origin, const Vec3& plane_normal, double extent_back);

// Whether triangle abc, projected, comes within `band` of the rim: a corner that near,
// corners on both sides, or the rim passing through it; and lies within the envelope.
bool meets_rim(const Footprint& fp, const std::array<Vec3, 3>& corners, double band);

// Whether triangle abc lies under the component: all corners inside the rim by at least
// `margin` and within the envelope.
bool under_footprint(const Footprint& fp, const Vec3& a, const Vec3& b, const Vec3& c,
                     double margin);

// The margin of under_footprint: faces that close to the rim stay in the strip, where the
// parameterization decides (a thirtieth of the component's smaller side).
double under_margin(const Footprint& fp);

}  // namespace semanticmesh::fusion::detail
