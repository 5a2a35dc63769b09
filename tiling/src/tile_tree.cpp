#include "semanticmesh/tiling/tile_tree.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/tiling/enu_anchor.hpp"
#include "semanticmesh/tiling/geodesy.hpp"

namespace semanticmesh::tiling {
namespace {

constexpr double kRadPerDeg = std::numbers::pi / 180.0;
// Below the smallest radius of curvature of the WGS84 ellipsoid (6335 km, the meridian at
// the equator): metres over it are radians of latitude or more.
constexpr double kMinRadius = 6.3e6;

// A geodetic box: what a region holds. Angles in radians, heights in metres.
struct Extent {
  double west = std::numeric_limits<double>::infinity();
  double south = std::numeric_limits<double>::infinity();
  double east = -std::numeric_limits<double>::infinity();
  double north = -std::numeric_limits<double>::infinity();
  double low = std::numeric_limits<double>::infinity();
  double high = -std::numeric_limits<double>::infinity();

  void grow(const Geodetic& g) {
    west = std::min(west, g.lon * kRadPerDeg);
    east = std::max(east, g.lon * kRadPerDeg);
    south = std::min(south, g.lat * kRadPerDeg);
    north = std::max(north, g.lat * kRadPerDeg);
    low = std::min(low, g.height);
    high = std::max(high, g.height);
  }
  void merge(const Extent& o) {
    west = std::min(west, o.west);
    east = std::max(east, o.east);
    south = std::min(south, o.south);
    north = std::max(north, o.north);
    low = std::min(low, o.low);
    high = std::max(high, o.high);
  }
};

struct Item {
  const TileContent* content = nullptr;
  double x = 0, y = 0;  // the box centre in the district's ENU plane, metres
  Extent extent;        // every point of the box
};

struct Built {
  TilesetNode node;
  Extent extent;
};

// The corners' geodetic box, padded: the faces of a box are flat, the ellipsoid is not,
// so a face's middle lies lower (and a little off in latitude) than its corners. The
// bulge of a convex quadratic over a box is below (half diagonal)^2 / (2 R); twice that,
// plus a millimetre, covers it and rounding.
Extent content_extent(const TileContent& c) {
  Extent e;
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner{(k & 1) ? c.box_max[0] : c.box_min[0], (k & 2) ? c.box_max[1] : c.box_min[1],
                      (k & 4) ? c.box_max[2] : c.box_min[2]};
    e.grow(ecef_to_geodetic(enu_to_ecef(c.transform, corner)));
  }
  const double half_diagonal = 0.5 * norm(sub(c.box_max, c.box_min));
  const double pad = half_diagonal * half_diagonal / kMinRadius + 1e-3;
  const double cos_lat = std::max(std::cos(std::max(std::abs(e.south), std::abs(e.north))), 1e-9);
  e.west -= pad / (kMinRadius * cos_lat);
  e.east += pad / (kMinRadius * cos_lat);
  e.south -= pad / kMinRadius;
  e.north += pad / kMinRadius;
  e.low -= pad;
  e.high += pad;
  return e;
}

// From the south-west bottom corner to the north-east top one, in metres.
double diagonal(const Extent& e) {
  const Vec3 a = geodetic_to_ecef({e.south / kRadPerDeg, e.west / kRadPerDeg, e.low});
  const Vec3 b = geodetic_to_ecef({e.north / kRadPerDeg, e.east / kRadPerDeg, e.high});
  return norm(sub(b, a));
}

Built leaf(const Item& item) {
  const TileContent& c = *item.content;
  Built b;
  b.extent = item.extent;
  TileBoundingVolume& v = b.node.bounding_volume;
  v.kind = TileBoundingVolume::Kind::Box;
  for (int i = 0; i < 3; ++i) {
    v.box[i] = 0.5 * (c.box_min[i] + c.box_max[i]);
    v.box[3 + 4 * i] = 0.5 * (c.box_max[i] - c.box_min[i]);  // half-axis i along axis i
  }
  b.node.geometric_error = c.geometric_error;
  b.node.transform = c.transform;
  b.node.content_uri = c.uri;
  return b;
}

// A tile over the square cell [x0, x0 + size) x [y0, y0 + size) of the district plane.
// `items` are in uri order, and partitions keep it.
Built build(std::vector<const Item*> items, double x0, double y0, double size, int depth,
            const TileTreeOptions& options) {
  Built out;
  std::vector<Built> children;
  for (;;) {
    if (items.size() <= options.max_leaves_per_tile || depth >= options.max_depth || !(size > 0)) {
      for (const Item* item : items)
        children.push_back(leaf(*item));
      break;
    }
    const double half = 0.5 * size;
    std::array<std::vector<const Item*>, 4> quadrants;
    for (const Item* item : items)
      quadrants[(item->x >= x0 + half ? 1 : 0) + (item->y >= y0 + half ? 2 : 0)].push_back(item);
    const auto occupied =
        std::count_if(quadrants.begin(), quadrants.end(), [](const auto& q) { return !q.empty(); });
    if (occupied == 1) {
      // Descend without a tile: a chain of single children would repeat one region.
      for (int q = 0; q < 4; ++q) {
        if (quadrants[q].empty()) continue;
        items = std::move(quadrants[q]);
        x0 += (q & 1) ? half : 0.0;
        y0 += (q & 2) ? half : 0.0;
      }
      size = half;
      ++depth;
      continue;
    }
    for (int q = 0; q < 4; ++q) {
      if (quadrants[q].empty()) continue;
      if (quadrants[q].size() == 1) {
        children.push_back(leaf(*quadrants[q][0]));
      } else {
        children.push_back(build(std::move(quadrants[q]), x0 + ((q & 1) ? half : 0.0),
                                 y0 + ((q & 2) ? half : 0.0), half, depth + 1, options));
      }
    }
    break;
  }
  double child_error = 0.0;
  for (Built& c : children) {
    out.extent.merge(c.extent);
    child_error = std::max(child_error, c.node.geometric_error);
    out.node.children.push_back(std::move(c.node));
  }
  TileBoundingVolume& v = out.node.bounding_volume;
  v.kind = TileBoundingVolume::Kind::Region;
  const Extent& e = out.extent;
  v.region = {e.west, e.south, e.east, e.north, e.low, e.high};
  out.node.geometric_error = std::max(diagonal(e), child_error);
  return out;
}

bool finite(const TileContent& c) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(c.box_min[i]) || !std::isfinite(c.box_max[i])) return false;
  }
  for (double t : c.transform) {
    if (!std::isfinite(t)) return false;
  }
  return std::isfinite(c.geometric_error);
}

Diagnostics check(const std::vector<TileContent>& contents) {
  Diagnostics d;
  if (contents.empty()) d.error("", 0, "a tileset needs at least one content");
  std::set<std::string> seen;
  for (size_t i = 0; i < contents.size(); ++i) {
    const TileContent& c = contents[i];
    std::string name = "content ";
    name += std::to_string(i);
    if (!c.uri.empty()) {
      name += " '";
      name += c.uri;
      name += "'";
    }
    if (c.uri.empty()) d.error("", 0, name + ": empty uri");
    if (!c.uri.empty() && !seen.insert(c.uri).second) d.error("", 0, name + ": uri repeated");
    if (!finite(c)) {
      d.error("", 0, name + ": a number in its box, transform or error is not finite");
      continue;
    }
    if (c.box_min[0] > c.box_max[0] || c.box_min[1] > c.box_max[1] || c.box_min[2] > c.box_max[2]) {
      d.error("", 0, name + ": box minimum above its maximum");
    }
    if (c.geometric_error < 0) d.error("", 0, name + ": negative geometric error");
  }
  return d;
}

}  // namespace

Result<TilesetNode> build_tile_tree(const std::vector<TileContent>& contents,
                                    const TileTreeOptions& options) {
  Diagnostics d = check(contents);
  if (d.has_errors()) return {std::nullopt, std::move(d)};

  std::vector<Item> items(contents.size());
  std::vector<Geodetic> centres(contents.size());
  Extent spread;
  for (size_t i = 0; i < contents.size(); ++i) {
    const TileContent& c = contents[i];
    items[i].content = &c;
    items[i].extent = content_extent(c);
    centres[i] = ecef_to_geodetic(enu_to_ecef(c.transform, scale(add(c.box_min, c.box_max), 0.5)));
    spread.grow(centres[i]);
  }
  // The quadtree splits a plane tangent at the middle of the district, in metres, so its
  // cells are square on the ground; min and max keep it independent of the input order.
  const GeographicLib::LocalCartesian plane(0.5 * (spread.south + spread.north) / kRadPerDeg,
                                            0.5 * (spread.west + spread.east) / kRadPerDeg, 0.0,
                                            GeographicLib::Geocentric::WGS84());
  double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
  double x_max = -x_min, y_max = -x_min;
  for (size_t i = 0; i < items.size(); ++i) {
    double z = 0;
    plane.Forward(centres[i].lat, centres[i].lon, centres[i].height, items[i].x, items[i].y, z);
    x_min = std::min(x_min, items[i].x), x_max = std::max(x_max, items[i].x);
    y_min = std::min(y_min, items[i].y), y_max = std::max(y_max, items[i].y);
  }
  std::vector<const Item*> order;
  for (const Item& item : items)
    order.push_back(&item);
  std::sort(order.begin(), order.end(),
            [](const Item* a, const Item* b) { return a->content->uri < b->content->uri; });
  Built root =
      build(std::move(order), x_min, y_min, std::max(x_max - x_min, y_max - y_min), 0, options);
  return make_result(std::move(root.node), std::move(d));
}

}  // namespace semanticmesh::tiling
