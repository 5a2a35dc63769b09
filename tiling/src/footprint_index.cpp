#include "semanticmesh/tiling/footprint_index.hpp"

#include <algorithm>
#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>
#include <cmath>

#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/tiling/geodesy.hpp"

namespace semanticmesh::tiling {
namespace {

namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;
using BoxPoint = bg::model::point<double, 2, bg::cs::cartesian>;
using Box = bg::model::box<BoxPoint>;
using Entry = std::pair<Box, int32_t>;  // a polygon's box, its entry in Impl::entries

// Distance to the ring's edges and whether p is inside it.
std::pair<double, bool> ring_distance(const Ring& ring, const Point2& p) {
  double d = 1e300;
  for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++)
    d = std::min(d, segment_distance(p, ring[i], ring[j]));
  return {d, ring_contains(ring, p)};
}

Box box_of(const Ring& ring) {
  Box b(BoxPoint(1e300, 1e300), BoxPoint(-1e300, -1e300));
  for (const Point2& p : ring)
    bg::expand(b, BoxPoint(p[0], p[1]));
  return b;
}

}  // namespace

Result<FootprintSet> footprints_in_frame(const FootprintSet& set, const LocalFrame& frame) {
  Diagnostics d;
  FootprintSet out = set;
  out.crs = frame.crs;
  std::optional<CrsTransform> transform;
  if (!set.crs) {
    d.warning("", 0,
              "the footprints carry no CRS: taken to be in the tile set's (" +
                  to_string(frame.crs).substr(0, 80) + ")");
  } else if (!(*set.crs == frame.crs)) {
    Result<CrsTransform> t = CrsTransform::create(*set.crs, frame.crs);
    if (!t) return {std::nullopt, std::move(t.diagnostics)};
    transform = std::move(*t);
  }
  for (Footprint& f : out.footprints) {
    for (FootprintPolygon& poly : f.polygons) {
      std::vector<Ring*> rings{&poly.outer};
      for (Ring& h : poly.holes)
        rings.push_back(&h);
      for (Ring* ring : rings) {
        for (Point2& p : *ring) {
          if (transform) {
            Result<Vec3> q = transform->apply({p[0], p[1], 0.0});
            if (!q) {
              return make_error<FootprintSet>("", 0,
                                              "footprint " + f.id + ": " +
                                                  q.diagnostics.items().front().message +
                                                  "; check the footprints' CRS");
            }
            p = {(*q)[0], (*q)[1]};
          }
          p = {p[0] - frame.origin[0], p[1] - frame.origin[1]};
        }
      }
    }
  }
  return make_result(std::move(out), std::move(d));
}

double signed_distance(const FootprintPolygon& polygon, const Point2& p) {
  auto [d, inside] = ring_distance(polygon.outer, p);
  for (const Ring& hole : polygon.holes) {
    auto [dh, in_hole] = ring_distance(hole, p);
    d = std::min(d, dh);
    inside = inside && !in_hole;
  }
  return inside ? d : -d;
}

struct FootprintIndex::Impl {
  const std::vector<Footprint>* footprints = nullptr;
  // One entry per polygon (a footprint may have several): its footprint and polygon.
  std::vector<std::pair<int32_t, size_t>> entries;
  bgi::rtree<Entry, bgi::rstar<16>> tree;  // polygon box -> entry

  const FootprintPolygon& polygon(int32_t e) const {
    return (*footprints)[entries[e].first].polygons[entries[e].second];
  }
};

FootprintIndex::FootprintIndex(const std::vector<Footprint>& footprints)
    : impl_(std::make_unique<Impl>()) {
  impl_->footprints = &footprints;
  std::vector<Entry> boxes;
  for (size_t f = 0; f < footprints.size(); ++f) {
    for (size_t k = 0; k < footprints[f].polygons.size(); ++k) {
      if (footprints[f].polygons[k].outer.size() < 3) continue;
      boxes.push_back(
          {box_of(footprints[f].polygons[k].outer), static_cast<int32_t>(impl_->entries.size())});
      impl_->entries.push_back({static_cast<int32_t>(f), k});
    }
  }
  impl_->tree = bgi::rtree<Entry, bgi::rstar<16>>(boxes.begin(), boxes.end());
}

FootprintIndex::FootprintIndex(FootprintIndex&&) noexcept = default;
FootprintIndex& FootprintIndex::operator=(FootprintIndex&&) noexcept = default;
FootprintIndex::~FootprintIndex() = default;

int32_t FootprintIndex::owner(const Point2& p, double tolerance) const {
  const Box query(BoxPoint(p[0] - tolerance, p[1] - tolerance),
                  BoxPoint(p[0] + tolerance, p[1] + tolerance));
  std::vector<Entry> hits;
  impl_->tree.query(bgi::intersects(query), std::back_inserter(hits));
  int32_t best = kNone;
  double best_depth = -tolerance;
  for (const auto& [box, e] : hits) {
    const int32_t f = impl_->entries[e].first;
    const double depth = signed_distance(impl_->polygon(e), p);
    if (depth < best_depth || (depth == best_depth && best != kNone && f > best)) continue;
    best = f;
    best_depth = depth;
  }
  return best;
}

std::vector<int32_t> FootprintIndex::overlapping(const Point2& lo, const Point2& hi,
                                                 double margin) const {
  const Box query(BoxPoint(lo[0] - margin, lo[1] - margin),
                  BoxPoint(hi[0] + margin, hi[1] + margin));
  std::vector<Entry> hits;
  impl_->tree.query(bgi::intersects(query), std::back_inserter(hits));
  std::vector<int32_t> out;
  for (const auto& [box, e] : hits)
    out.push_back(impl_->entries[e].first);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace semanticmesh::tiling
