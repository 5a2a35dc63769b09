#include "semanticmesh/tiling/tile_tree.hpp"

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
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

struct Built {
  TilesetNode node;
  Extent extent;
};

// `above` (column-major 4x4, affine) inverted; empty when singular.
std::optional<std::array<double, 16>> inverse(const std::array<double, 16>& m) {
  // The 3x3 part by cofactors, then the translation: x = M^-1 (y - t).
  const double a = m[0], b = m[4], c = m[8], d = m[1], e = m[5], f = m[9], g = m[2], h = m[6],
               i = m[10];
  const double det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  if (!std::isfinite(det) || det == 0) return std::nullopt;
  const double r[9] = {(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det,
                       (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
                       (d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det};
  std::array<double, 16> out{};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col)
      out[col * 4 + row] = r[row * 3 + col];
    out[12 + row] = -(r[row * 3] * m[12] + r[row * 3 + 1] * m[13] + r[row * 3 + 2] * m[14]);
  }
  out[15] = 1;
  return out;
}

// a * b, column-major: b applied first.
std::array<double, 16> multiply(const std::array<double, 16>& a, const std::array<double, 16>& b) {
  std::array<double, 16> out{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      double v = 0;
      for (int k = 0; k < 4; ++k)
        v += a[k * 4 + row] * b[col * 4 + k];
      out[col * 4 + row] = v;
    }
  }
  return out;
}

constexpr std::array<double, 16> kIdentity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

// A tile of content `c`, whose frame's transform to ECEF is c.transform; the tile's own
// transform is relative to `above`, the frame of its nearest ancestor with one (tile
// transforms compound down the tree).
TilesetNode content_tile(const TileContent& c, const std::array<double, 16>& above_inverse) {
  TilesetNode node;
  TileBoundingVolume& v = node.bounding_volume;
  v.kind = TileBoundingVolume::Kind::Box;
  for (int i = 0; i < 3; ++i) {
    v.box[i] = 0.5 * (c.box_min[i] + c.box_max[i]);
    v.box[3 + 4 * i] = 0.5 * (c.box_max[i] - c.box_min[i]);  // half-axis i along axis i
  }
  node.geometric_error = c.geometric_error;
  node.transform = multiply(above_inverse, c.transform);
  node.content_uri = c.uri;
  return node;
}

struct TreeBuilder {
  const TilePlan& plan;
  const std::map<std::string, TileContent>& leaves;
  const std::vector<std::optional<TileContent>>& node_contents;

  // Nothing when no content is under tile n.
  std::optional<Built> build(size_t n, const std::array<double, 16>& above_inverse) const {
    const TilePlanNode& tile = plan.nodes[n];
    const std::optional<TileContent>& own = node_contents[n];
    // An inner tile with content has a frame: its children's transforms are relative to it.
    std::array<double, 16> below_inverse = above_inverse;
    if (own) {
      const auto inv = inverse(own->transform);
      if (inv) below_inverse = *inv;
    }
    Built out;
    std::vector<Built> children;
    for (size_t k : tile.contents) {
      const auto it = leaves.find(plan.contents[k].uri);
      if (it == leaves.end()) continue;
      children.push_back({content_tile(it->second, below_inverse), content_extent(it->second)});
    }
    for (size_t child : tile.children) {
      std::optional<Built> b = build(child, below_inverse);
      if (b) children.push_back(std::move(*b));
    }
    if (children.empty() && !own) return std::nullopt;
    double child_error = 0.0;
    for (Built& c : children) {
      out.extent.merge(c.extent);
      child_error = std::max(child_error, c.node.geometric_error);
      out.node.children.push_back(std::move(c.node));
    }
    if (own) {
      out.extent.merge(content_extent(*own));
      const TilesetNode t = content_tile(*own, above_inverse);
      out.node.transform = t.transform;
      out.node.content_uri = own->uri;
      out.node.refine = TileRefine::Replace;
    }
    TileBoundingVolume& v = out.node.bounding_volume;
    v.kind = TileBoundingVolume::Kind::Region;
    const Extent& e = out.extent;
    v.region = {e.west, e.south, e.east, e.north, e.low, e.high};
    out.node.geometric_error = std::max(own ? own->geometric_error : diagonal(e), child_error);
    return out;
  }
};

// A tile without content refines as soon as its parent does: never a larger error.
void clamp_errors(TilesetNode& node, double parent_error) {
  if (node.content_uri.empty() || node.refine == TileRefine::Add)
    node.geometric_error = std::min(node.geometric_error, parent_error);
  for (TilesetNode& c : node.children)
    clamp_errors(c, node.geometric_error);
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

struct Planner {
  TilePlan& plan;
  const TileTreeOptions& options;

  // The tile over the square cell [x0, x0 + size) x [y0, y0 + size); `items` by uri.
  size_t node(std::vector<size_t> items, double x0, double y0, double size, int depth,
              const std::string& name, int parent) {
    const size_t index = plan.nodes.size();
    plan.nodes.push_back({name, {}, {}, parent});
    std::string path = name;  // with the digits of cells passed without a tile
    for (;;) {
      if (items.size() <= options.max_leaves_per_tile || depth >= options.max_depth ||
          !(size > 0)) {
        plan.nodes[index].contents = std::move(items);
        return index;
      }
      const double half = 0.5 * size;
      std::array<std::vector<size_t>, 4> quadrants;
      for (size_t i : items) {
        const PlannedContent& c = plan.contents[i];
        quadrants[(c.x >= x0 + half ? 1 : 0) + (c.y >= y0 + half ? 2 : 0)].push_back(i);
      }
      const auto occupied = std::count_if(quadrants.begin(), quadrants.end(),
                                          [](const auto& q) { return !q.empty(); });
      if (occupied == 1) {
        // Descend without a tile: a chain of single children would repeat one region.
        for (int q = 0; q < 4; ++q) {
          if (quadrants[q].empty()) continue;
          items = std::move(quadrants[q]);
          x0 += (q & 1) ? half : 0.0;
          y0 += (q & 2) ? half : 0.0;
          path += static_cast<char>('0' + q);
        }
        size = half;
        ++depth;
        continue;
      }
      for (int q = 0; q < 4; ++q) {
        if (quadrants[q].size() == 1) {
          plan.nodes[index].contents.push_back(quadrants[q][0]);
        } else if (!quadrants[q].empty()) {
          const size_t child = node(std::move(quadrants[q]), x0 + ((q & 1) ? half : 0.0),
                                    y0 + ((q & 2) ? half : 0.0), half, depth + 1,
                                    path + static_cast<char>('0' + q), static_cast<int>(index));
          plan.nodes[index].children.push_back(child);
        }
      }
      std::sort(plan.nodes[index].contents.begin(), plan.nodes[index].contents.end());
      return index;
    }
  }
};

}  // namespace

Result<TilePlan> plan_tile_tree(std::vector<PlannedContent> contents,
                                const TileTreeOptions& options) {
  Diagnostics d;
  if (contents.empty()) d.error("", 0, "a tileset needs at least one content");
  std::sort(contents.begin(), contents.end(),
            [](const PlannedContent& a, const PlannedContent& b) { return a.uri < b.uri; });
  for (size_t i = 0; i < contents.size(); ++i) {
    const PlannedContent& c = contents[i];
    if (c.uri.empty()) d.error("", 0, "content " + std::to_string(i) + ": empty uri");
    if (i > 0 && !c.uri.empty() && c.uri == contents[i - 1].uri)
      d.error("", 0, "content '" + c.uri + "': uri repeated");
    if (!std::isfinite(c.x) || !std::isfinite(c.y))
      d.error("", 0, "content '" + c.uri + "': its planned position is not finite");
  }
  if (d.has_errors()) return {std::nullopt, std::move(d)};
  double x_min = std::numeric_limits<double>::infinity(), y_min = x_min;
  double x_max = -x_min, y_max = -x_min;
  for (const PlannedContent& c : contents) {
    x_min = std::min(x_min, c.x), x_max = std::max(x_max, c.x);
    y_min = std::min(y_min, c.y), y_max = std::max(y_max, c.y);
  }
  TilePlan plan;
  plan.contents = std::move(contents);
  std::vector<size_t> all(plan.contents.size());
  for (size_t i = 0; i < all.size(); ++i)
    all[i] = i;
  Planner{plan, options}.node(std::move(all), x_min, y_min, std::max(x_max - x_min, y_max - y_min),
                              0, "r", -1);
  plan.node_of_content.assign(plan.contents.size(), -1);
  for (size_t n = 0; n < plan.nodes.size(); ++n) {
    for (size_t k : plan.nodes[n].contents)
      plan.node_of_content[k] = static_cast<int>(n);
  }
  return make_result(std::move(plan), std::move(d));
}

Result<TilesetNode> build_tile_tree(const TilePlan& plan,
                                    const std::map<std::string, TileContent>& leaves,
                                    const std::vector<std::optional<TileContent>>& node_contents) {
  std::vector<TileContent> all;
  for (const auto& [uri, c] : leaves)
    all.push_back(c);
  for (const auto& c : node_contents) {
    if (c) all.push_back(*c);
  }
  Diagnostics d = all.empty() ? Diagnostics{} : check(all);
  if (node_contents.size() != plan.nodes.size())
    d.error("", 0, "one content or none per planned tile is needed");
  if (d.has_errors() || plan.nodes.empty()) return {std::nullopt, std::move(d)};
  std::optional<Built> root = TreeBuilder{plan, leaves, node_contents}.build(0, kIdentity);
  if (!root) {
    d.error("", 0, "none of the planned contents was written");
    return {std::nullopt, std::move(d)};
  }
  for (TilesetNode& c : root->node.children)
    clamp_errors(c, root->node.geometric_error);
  return make_result(std::move(root->node), std::move(d));
}

Result<TilesetNode> build_tile_tree(const std::vector<TileContent>& contents,
                                    const TileTreeOptions& options) {
  Diagnostics d = check(contents);
  if (d.has_errors()) return {std::nullopt, std::move(d)};
  // The quadtree splits a plane tangent at the middle of the district, in metres, so its
  // cells are square on the ground; min and max keep it independent of the input order.
  std::vector<Geodetic> centres(contents.size());
  Extent spread;
  for (size_t i = 0; i < contents.size(); ++i) {
    const TileContent& c = contents[i];
    centres[i] = ecef_to_geodetic(enu_to_ecef(c.transform, scale(add(c.box_min, c.box_max), 0.5)));
    spread.grow(centres[i]);
  }
  const GeographicLib::LocalCartesian plane(0.5 * (spread.south + spread.north) / kRadPerDeg,
                                            0.5 * (spread.west + spread.east) / kRadPerDeg, 0.0,
                                            GeographicLib::Geocentric::WGS84());
  std::vector<PlannedContent> planned(contents.size());
  std::map<std::string, TileContent> leaves;
  for (size_t i = 0; i < contents.size(); ++i) {
    double z = 0;
    planned[i].uri = contents[i].uri;
    plane.Forward(centres[i].lat, centres[i].lon, centres[i].height, planned[i].x, planned[i].y, z);
    leaves.emplace(contents[i].uri, contents[i]);
  }
  Result<TilePlan> plan = plan_tile_tree(std::move(planned), options);
  if (!plan) return {std::nullopt, std::move(plan.diagnostics)};
  Result<TilesetNode> tree =
      build_tile_tree(*plan, leaves, std::vector<std::optional<TileContent>>(plan->nodes.size()));
  d.append(tree.diagnostics);
  if (!tree) return {std::nullopt, std::move(d)};
  return make_result(std::move(*tree), std::move(d));
}

double tileset_geometric_error(const TilesetNode& root) {
  if (root.bounding_volume.kind != TileBoundingVolume::Kind::Region) return root.geometric_error;
  const auto& r = root.bounding_volume.region;
  Extent e;
  e.west = r[0], e.south = r[1], e.east = r[2], e.north = r[3], e.low = r[4], e.high = r[5];
  return std::max(diagonal(e), root.geometric_error);
}

}  // namespace semanticmesh::tiling
