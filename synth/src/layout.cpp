#include "layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "random.hpp"

namespace semanticmesh::synth::detail {
namespace {

constexpr double kLot = 32.0;    // lot pitch: 26 m of building room and a 6 m street
constexpr double kStart = 23.0;  // first lot corner: tile borders cut through buildings

int columns(int buildings) {
  return std::max(1, static_cast<int>(std::ceil(std::sqrt(buildings))));
}

WallRing rectangle(double x0, double y0, double x1, double y1) {
  return {WallCurve::line({x0, y0}, {x1, y0}), WallCurve::line({x1, y0}, {x1, y1}),
          WallCurve::line({x1, y1}, {x0, y1}), WallCurve::line({x0, y1}, {x0, y0})};
}

WallRing reversed(const WallRing& ring) {
  WallRing out;
  for (auto it = ring.rbegin(); it != ring.rend(); ++it)
    out.push_back(WallCurve::line(it->b, it->a));
  return out;
}

void make_shape(BuildingPlan& p, Rng& rng) {
  const double cx = p.lot_centre[0], cy = p.lot_centre[1];
  const double w = rng.uniform(12, 24), d = rng.uniform(10, 22);
  const double x0 = cx - w / 2, x1 = cx + w / 2, y0 = cy - d / 2, y1 = cy + d / 2;
  switch (p.shape) {
    case Shape::Rectangle:
      p.rings = {rectangle(x0, y0, x1, y1)};
      break;
    case Shape::LShape: {
      const double xm = x0 + w * rng.uniform(0.45, 0.6), ym = y0 + d * rng.uniform(0.45, 0.6);
      p.rings = {{WallCurve::line({x0, y0}, {x1, y0}), WallCurve::line({x1, y0}, {x1, ym}),
                  WallCurve::line({x1, ym}, {xm, ym}), WallCurve::line({xm, ym}, {xm, y1}),
                  WallCurve::line({xm, y1}, {x0, y1}), WallCurve::line({x0, y1}, {x0, y0})}};
      break;
    }
    case Shape::Courtyard: {
      const double s = rng.uniform(20, 25), c = s * rng.uniform(0.35, 0.45);
      p.rings = {rectangle(cx - s / 2, cy - s / 2, cx + s / 2, cy + s / 2),
                 reversed(rectangle(cx - c / 2, cy - c / 2, cx + c / 2, cy + c / 2))};
      break;
    }
    case Shape::ArcFront: {
      // The south front bulges out as a circular arc of sagitta h.
      const double h = rng.uniform(1.5, 3.5);
      const double half = w / 2;
      const double r = (half * half + h * h) / (2 * h);
      const Point2 c{cx, y0 + r - h};
      const double a0 = std::atan2(y0 - c[1], x0 - c[0]);
      const double a1 = std::atan2(y0 - c[1], x1 - c[0]);
      WallCurve front = WallCurve::arc(c, r, a0, a1 - a0);
      front.a = {x0, y0};  // exact corners, shared with the side walls
      front.b = {x1, y0};
      p.rings = {{front, WallCurve::line({x1, y0}, {x1, y1}), WallCurve::line({x1, y1}, {x0, y1}),
                  WallCurve::line({x0, y1}, {x0, y0})}};
      break;
    }
    case Shape::Cylinder: {
      const double r = rng.uniform(6, 11);
      p.rings = {{WallCurve::arc({cx, cy}, r, -std::numbers::pi / 2, 2 * std::numbers::pi)}};
      break;
    }
  }
}

bool allowed(const std::vector<FacadeKind>& kinds, FacadeKind k) {
  return std::find(kinds.begin(), kinds.end(), k) != kinds.end();
}

// Kinds that fit the walls: curved sampling for arcs, the straight-wall kinds for lines.
bool fits(FacadeKind k, bool curved_shape) {
  return k == FacadeKind::Photogrammetric || (k == FacadeKind::Curved) == curved_shape;
}

// `u` in [0, 1) over the shapes some allowed kind can take, in the same proportions as
// when all can (then `u` maps exactly as it always has: the default district is unchanged).
Shape draw_shape(double u, const std::vector<FacadeKind>& kinds) {
  bool straight = false, curved = false;
  for (FacadeKind k : kinds) {
    straight = straight || fits(k, false);
    curved = curved || fits(k, true);
  }
  const double v = straight && curved ? u : straight ? u * 0.77 : 0.77 + u * 0.23;
  return v < 0.4    ? Shape::Rectangle
         : v < 0.62 ? Shape::LShape
         : v < 0.77 ? Shape::Courtyard
         : v < 0.9  ? Shape::ArcFront
                    : Shape::Cylinder;
}

// One of the allowed kinds that fit, equally likely; a single candidate draws nothing.
// With the default kinds this is the old rule draw for draw: curved shapes are curved,
// straight ones planar when uniform() < 0.5, else noisy.
FacadeKind draw_facade_kind(bool curved_shape, const std::vector<FacadeKind>& kinds, Rng& rng) {
  std::vector<FacadeKind> candidates;
  for (FacadeKind k : kAllFacadeKinds) {
    if (allowed(kinds, k) && fits(k, curved_shape)) candidates.push_back(k);
  }
  if (candidates.size() == 1) return candidates[0];
  const auto n = static_cast<double>(candidates.size());
  return candidates[std::min(candidates.size() - 1, static_cast<size_t>(rng.uniform() * n))];
}

}  // namespace

const char* shape_name(Shape s) {
  switch (s) {
    case Shape::Rectangle:
      return "rectangle";
    case Shape::LShape:
      return "l-shape";
    case Shape::Courtyard:
      return "courtyard";
    case Shape::ArcFront:
      return "arc-front";
    case Shape::Cylinder:
      return "cylinder";
  }
  return "";
}

double terrain_height(double x, double y) {
  return 2.0 * std::sin(x / 170.0) + 1.5 * std::cos(y / 130.0) + 0.5 * std::sin((x + y) / 60.0);
}

Extent district_extent(const SynthOptions& options) {
  const int cols = columns(options.buildings);
  const int rows = (options.buildings + cols - 1) / cols;
  return {0.0, 0.0, 2 * kStart + cols * kLot, 2 * kStart + rows * kLot};
}

std::vector<BuildingPlan> plan_district(const SynthOptions& options) {
  std::vector<BuildingPlan> plans(static_cast<size_t>(options.buildings));
  const int cols = columns(options.buildings);
  for (int i = 0; i < options.buildings; ++i) {
    BuildingPlan& p = plans[i];
    Rng rng = Rng::stream(options.seed, static_cast<uint64_t>(i), 1);
    p.index = i;
    char id[16];
    std::snprintf(id, sizeof id, "b%04d", i + 1);
    p.id = id;
    p.lot_centre = {kStart + (i % cols + 0.5) * kLot, kStart + (i / cols + 0.5) * kLot};
    p.shape = draw_shape(rng.uniform(), options.facade_kinds);
    const bool curved_shape = p.shape == Shape::ArcFront || p.shape == Shape::Cylinder;
    p.facade = draw_facade_kind(curved_shape, options.facade_kinds, rng);
    const double f = rng.uniform();
    // Mostly low, a few towers; photogrammetric buildings up to 6 floors, since their
    // 2-5 cm triangles make about 7,000 faces per window (a building stays under 0.6 M).
    const double extra_floors = p.facade == FacadeKind::Photogrammetric ? 4.999 : 18.999;
    p.floors = 2 + static_cast<int>(extra_floors * f * f * f);
    make_shape(p, rng);
    p.roof =
        p.shape == Shape::Rectangle && p.floors <= 5 && rng.chance(0.6) ? Roof::Gable : Roof::Flat;
    p.balconies = !curved_shape && p.floors >= 3 && rng.chance(0.35);
    for (uint8_t& c : p.colour)
      c = static_cast<uint8_t>(rng.uniform_int(150, 235));

    p.min_x = p.min_y = 1e300;
    p.max_x = p.max_y = -1e300;
    double ground_min = 1e300, ground_max = -1e300;
    for (const Point2& q : footprint_ring(p.rings[0])) {
      p.min_x = std::min(p.min_x, q[0]);
      p.max_x = std::max(p.max_x, q[0]);
      p.min_y = std::min(p.min_y, q[1]);
      p.max_y = std::max(p.max_y, q[1]);
      const double h = terrain_height(q[0], q[1]);
      ground_min = std::min(ground_min, h);
      ground_max = std::max(ground_max, h);
    }
    // Floors start at the highest terrain point, walls reach below the lowest one.
    p.ground_z = std::ceil(ground_max * 10) / 10;
    p.base_z = std::floor((ground_min - 0.3) * 10) / 10;
    p.eave_z = p.ground_z + p.floors * kFloorHeight + 0.6;  // a parapet above the top floor
    if (p.roof == Roof::Gable) {
      p.gable_along_x = (p.max_x - p.min_x) >= (p.max_y - p.min_y);
      const double span = p.gable_along_x ? p.max_y - p.min_y : p.max_x - p.min_x;
      p.ridge_rise = std::round(span * rng.uniform(0.25, 0.45) * 10) / 10;
    }
  }
  return plans;
}

}  // namespace semanticmesh::synth::detail
