// ENU anchors (where a mesh sits on the globe) and the 3D Tiles hierarchy over them.

#include <gtest/gtest.h>

#include <GeographicLib/TransverseMercator.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <set>

#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/tiling/enu_anchor.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/tile_tree.hpp"
#include "test_support.hpp"

namespace semanticmesh::tiling {
namespace {

constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;

const LocalFrame kUtm{*parse_crs("EPSG:32650"), {512000, 3456000, 0}};

Vec3 mul(const Mat3& m, const Vec3& v) {
  return {dot(m[0], v), dot(m[1], v), dot(m[2], v)};
}

void expect_orthonormal(const Mat3& m, double tolerance) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      // Rows and columns alike.
      EXPECT_NEAR(dot(m[i], m[j]), i == j ? 1.0 : 0.0, tolerance) << i << "," << j;
      const Vec3 ci{m[0][i], m[1][i], m[2][i]}, cj{m[0][j], m[1][j], m[2][j]};
      EXPECT_NEAR(dot(ci, cj), i == j ? 1.0 : 0.0, tolerance) << i << "," << j;
    }
  }
  EXPECT_NEAR(dot(cross(m[0], m[1]), m[2]), 1.0, tolerance);  // a rotation, not a mirror
}

TEST(EnuAnchor, TransformOriginMapsBackToThePointInTheCrs) {
  const Vec3 point{35.5, -20.25, 12.0};
  Result<EnuAnchor> a = enu_anchor(kUtm, point);
  ASSERT_TRUE(a.ok());
  const Vec3 ecef{a->transform[12], a->transform[13], a->transform[14]};
  EXPECT_EQ(ecef, a->ecef);
  EXPECT_EQ(a->transform[15], 1.0);

  // Through PROJ's geocentric CRS...
  Result<CrsTransform> from_ecef = CrsTransform::create(*parse_crs("EPSG:4978"), kUtm.crs);
  ASSERT_TRUE(from_ecef.ok());
  Result<Vec3> back = from_ecef->apply(ecef);
  ASSERT_TRUE(back.ok());
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR((*back)[i] - kUtm.origin[i], point[i], 1e-3) << i;
  // ...and through GeographicLib's geodetic coordinates and PROJ from WGS84.
  const Geodetic g = ecef_to_geodetic(ecef);
  Result<CrsTransform> from_wgs84 = CrsTransform::create(*parse_crs("EPSG:4326"), kUtm.crs);
  ASSERT_TRUE(from_wgs84.ok());
  Result<Vec3> again = from_wgs84->apply({g.lon, g.lat, g.height});
  ASSERT_TRUE(again.ok());
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR((*again)[i] - kUtm.origin[i], point[i], 1e-3) << i;
}

TEST(EnuAnchor, TransformColumnsAreEastNorthUpAtThePoint) {
  Result<EnuAnchor> a = enu_anchor(kUtm, {0, 0, 0});
  ASSERT_TRUE(a.ok());
  const double lat = a->geodetic.lat * kRadPerDeg, lon = a->geodetic.lon * kRadPerDeg;
  const Vec3 east{-std::sin(lon), std::cos(lon), 0};
  const Vec3 north{-std::sin(lat) * std::cos(lon), -std::sin(lat) * std::sin(lon), std::cos(lat)};
  const Vec3 up{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
  const Vec3 expected[3] = {east, north, up};
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(a->transform[4 * c + r], expected[c][r], 1e-12) << c << "," << r;
    EXPECT_EQ(a->transform[4 * c + 3], 0.0);
  }
  // UTM zone 50N: the origin is near 31.2 N, 117.1 E.
  EXPECT_NEAR(a->geodetic.lat, 31.23, 0.01);
  EXPECT_NEAR(a->geodetic.lon, 117.125, 0.01);
}

TEST(EnuAnchor, RotationTurnsGridNorthByTheMeridianConvergence) {
  Result<EnuAnchor> a = enu_anchor(kUtm, {300, -200, 25});
  ASSERT_TRUE(a.ok());
  expect_orthonormal(a->rotation, 1e-12);
  // GeographicLib's UTM gives convergence (grid north, clockwise from true north) and
  // point scale independently of PROJ.
  double x = 0, y = 0, gamma = 0, k = 0;
  GeographicLib::TransverseMercator::UTM().Forward(117.0, a->geodetic.lat, a->geodetic.lon, x, y,
                                                   gamma, k);
  EXPECT_NEAR(x + 500000, kUtm.origin[0] + 300, 1e-3);  // the same point
  const double g = gamma * kRadPerDeg;
  EXPECT_GT(g, 1e-4);  // east of the central meridian in the north: positive, ~0.06 deg
  EXPECT_LT(g, 2e-3);
  const Vec3 north = mul(a->rotation, {0, 1, 0});
  EXPECT_NEAR(north[0], std::sin(g), 1e-8);
  EXPECT_NEAR(north[1], std::cos(g), 1e-8);
  EXPECT_NEAR(north[2], 0.0, 1e-8);
  const Vec3 east = mul(a->rotation, {1, 0, 0});
  EXPECT_NEAR(east[0], std::cos(g), 1e-8);
  EXPECT_NEAR(east[1], -std::sin(g), 1e-8);
  EXPECT_NEAR(a->rotation[2][2], 1.0, 1e-12);  // heights stay heights
  // True metres at the point's height: 25 m above the ellipsoid adds 25 / R.
  EXPECT_NEAR(a->scale, (1.0 / k) * (1.0 + 25.0 / 6.367e6), 5e-8);
}

TEST(EnuAnchor, AnchoredPositionsLandWhereTheFramePutsThem) {
  Result<FrameToGlobe> globe = FrameToGlobe::create(kUtm);
  ASSERT_TRUE(globe.ok());
  const Vec3 point{300, -200, 25};
  Result<EnuAnchor> a = enu_anchor(*globe, point);
  ASSERT_TRUE(a.ok());
  // A GLB vertex 50 m off the anchor: transform * R * (p - point), the horizontal scaled,
  // lands within a millimetre of the truth; unscaled, 2 cm off (UTM's 0.9996 scale).
  const Vec3 p = add(point, {40, 30, 5});
  Vec3 d = sub(p, point);
  Result<Vec3> truth = globe->to_ecef(p);
  ASSERT_TRUE(truth.ok());
  const double unscaled = norm(sub(enu_to_ecef(a->transform, to_anchor_enu(*a, p)), *truth));
  EXPECT_GT(unscaled, 0.01);
  EXPECT_LT(unscaled, 0.03);
  d[0] *= a->scale;
  d[1] *= a->scale;
  EXPECT_LT(norm(sub(enu_to_ecef(a->transform, mul(a->rotation, d)), *truth)), 1e-3);
}

TEST(EnuAnchor, EnuFrameAtThePointGivesTheIdentity) {
  const LocalFrame enu{*parse_crs("ENU:31.2,117.1"), {0, 0, 50}};
  Result<EnuAnchor> a = enu_anchor(enu, {0, 0, 0});
  ASSERT_TRUE(a.ok());
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j)
      EXPECT_NEAR(a->rotation[i][j], i == j ? 1.0 : 0.0, 1e-9) << i << "," << j;
  }
  EXPECT_NEAR(a->scale, 1.0, 1e-9);
  const Vec3 expected = geodetic_to_ecef({31.2, 117.1, 50});
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(a->ecef[i], expected[i], 1e-6);
}

TEST(EnuAnchor, EnuFrameElsewhereIsARigidMotion) {
  // 2 km from the tangent point the frames tilt by 2e-4 rad; the map stays rigid.
  const LocalFrame enu{*parse_crs("ENU:31.2,117.1"), {0, 0, 0}};
  Result<FrameToGlobe> globe = FrameToGlobe::create(enu);
  ASSERT_TRUE(globe.ok());
  const Vec3 point{1500, -1300, 20};
  Result<EnuAnchor> a = enu_anchor(*globe, point);
  ASSERT_TRUE(a.ok());
  expect_orthonormal(a->rotation, 1e-12);
  EXPECT_GT(std::abs(a->rotation[2][0]) + std::abs(a->rotation[2][1]), 1e-4);  // tilted
  const Vec3 p = add(point, {-30, 45, 12});
  Result<Vec3> truth = globe->to_ecef(p);
  ASSERT_TRUE(truth.ok());
  EXPECT_LT(norm(sub(enu_to_ecef(a->transform, to_anchor_enu(*a, p)), *truth)), 1e-6);
}

TEST(EnuAnchor, UnknownCrsIsAnError) {
  Result<EnuAnchor> a = enu_anchor({*parse_crs("EPSG:999999"), {0, 0, 0}}, {0, 0, 0});
  EXPECT_FALSE(a.ok());
  EXPECT_TRUE(a.diagnostics.has_errors());
  EXPECT_TRUE(testing::has_error(a.diagnostics, "", 0, "PROJ does not know the CRS 'EPSG:999999'"));
}

// A district in UTM: nx x ny buildings on 32 m lots, each anchored at its footprint's
// centre, plus two 100 m remainder tiles; boxes hold the rotated building corners.
std::vector<TileContent> district(int nx, int ny) {
  Result<FrameToGlobe> globe = FrameToGlobe::create(kUtm);
  std::vector<TileContent> out;
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Vec3 centre{32.0 * i + 16, 32.0 * j + 16, 0};
      const double w = 10 + (i * 7 + j * 3) % 12, depth = 8 + (i + 2 * j) % 9;
      const double height = 6 + 3 * ((i * 5 + j) % 7);
      Result<EnuAnchor> a = enu_anchor(*globe, centre);
      TileContent c;
      c.uri = "buildings/b";
      c.uri += std::to_string(100 + j * nx + i);
      c.uri += ".glb";
      c.transform = a->transform;
      c.box_min = {1e9, 1e9, 1e9};
      c.box_max = {-1e9, -1e9, -1e9};
      for (int k = 0; k < 8; ++k) {
        const Vec3 p = add(centre, {(k & 1) ? w / 2 : -w / 2, (k & 2) ? depth / 2 : -depth / 2,
                                    (k & 4) ? height : 0.0});
        const Vec3 q = to_anchor_enu(*a, p);
        for (int m = 0; m < 3; ++m) {
          c.box_min[m] = std::min(c.box_min[m], q[m]);
          c.box_max[m] = std::max(c.box_max[m], q[m]);
        }
      }
      out.push_back(c);
    }
  }
  for (int t = 0; t < 2; ++t) {
    Result<EnuAnchor> a = enu_anchor(*globe, {50.0 + 100 * t, 50, 0});
    TileContent c;
    c.uri = "remainder/Tile_+00";
    c.uri += std::to_string(t);
    c.uri += "_+000.glb";
    c.transform = a->transform;
    c.box_min = {-50, -50, -2};
    c.box_max = {50, 50, 15};
    c.geometric_error = 0.5;
    out.push_back(c);
  }
  return out;
}

bool in_region(const std::array<double, 6>& r, const Geodetic& g) {
  const double lon = g.lon * kRadPerDeg, lat = g.lat * kRadPerDeg;
  return lon >= r[0] && lat >= r[1] && lon <= r[2] && lat <= r[3] && g.height >= r[4] &&
         g.height <= r[5];
}

// Corners, edge middles, face centres and the centre of a leaf's box, in ECEF.
std::vector<Vec3> box_samples(const TilesetNode& leaf) {
  const std::array<double, 12>& b = leaf.bounding_volume.box;
  std::vector<Vec3> out;
  for (int i = -1; i <= 1; ++i) {
    for (int j = -1; j <= 1; ++j) {
      for (int k = -1; k <= 1; ++k) {
        Vec3 p{b[0], b[1], b[2]};
        p = add(p, scale({b[3], b[4], b[5]}, i));
        p = add(p, scale({b[6], b[7], b[8]}, j));
        p = add(p, scale({b[9], b[10], b[11]}, k));
        out.push_back(enu_to_ecef(*leaf.transform, p));
      }
    }
  }
  return out;
}

TEST(TileTree, ParentsHoldTheirChildrenAndErrorsDecrease) {
  const std::vector<TileContent> contents = district(7, 5);
  TileTreeOptions options;
  options.max_leaves_per_tile = 4;
  Result<TilesetNode> root = build_tile_tree(contents, options);
  ASSERT_TRUE(root.ok());
  ASSERT_EQ(root->bounding_volume.kind, TileBoundingVolume::Kind::Region);
  EXPECT_FALSE(root->transform.has_value());

  std::vector<std::string> uris;
  std::vector<Vec3> everything;  // samples of every leaf box, ECEF
  int depth_max = 0;
  std::function<void(const TilesetNode&, int)> visit = [&](const TilesetNode& node, int depth) {
    depth_max = std::max(depth_max, depth);
    EXPECT_EQ(node.refine, TileRefine::Add);
    if (node.children.empty()) {  // a leaf: one content in its own frame
      EXPECT_EQ(node.bounding_volume.kind, TileBoundingVolume::Kind::Box);
      EXPECT_TRUE(node.transform.has_value());
      uris.push_back(node.content_uri);
      return;
    }
    EXPECT_EQ(node.bounding_volume.kind, TileBoundingVolume::Kind::Region);
    EXPECT_TRUE(node.content_uri.empty());
    EXPECT_FALSE(node.transform.has_value());
    EXPECT_GE(node.children.size(), 2u);  // no chains of single children
    const std::array<double, 6>& r = node.bounding_volume.region;
    for (const TilesetNode& c : node.children) {
      EXPECT_LE(c.geometric_error, node.geometric_error);
      if (c.children.empty()) {
        for (const Vec3& p : box_samples(c)) {
          EXPECT_TRUE(in_region(r, ecef_to_geodetic(p))) << c.content_uri;
          everything.push_back(p);
        }
      } else {
        const std::array<double, 6>& cr = c.bounding_volume.region;
        // Strictly smaller where the region is: a remainder tile's box may span its
        // quadrant's siblings, and then parent and child cover the same ground.
        if (cr != r) {
          EXPECT_LT(c.geometric_error, node.geometric_error);
        }
        EXPECT_TRUE(cr[0] >= r[0] && cr[1] >= r[1] && cr[2] <= r[2] && cr[3] <= r[3] &&
                    cr[4] >= r[4] && cr[5] <= r[5]);
      }
      visit(c, depth + 1);
    }
  };
  visit(*root, 0);
  EXPECT_GE(depth_max, 3);
  EXPECT_EQ(everything.size(), 27u * 37u);

  // Every content exactly once, each leaf as given.
  std::vector<std::string> expected;
  for (const TileContent& c : contents)
    expected.push_back(c.uri);
  std::sort(expected.begin(), expected.end());
  std::sort(uris.begin(), uris.end());
  EXPECT_EQ(uris, expected);

  // The root's error is the district's diagonal: no less than the widest span between
  // two points of it (the region's diagonal has a few millimetres of padding on it).
  double span = 0;
  for (const Vec3& p : everything) {
    for (const Vec3& q : everything)
      span = std::max(span, norm(sub(p, q)));
  }
  EXPECT_GT(span, 250.0);  // 7 x 5 lots of 32 m, 26 m from the lowest to the highest
  EXPECT_GE(root->geometric_error, span);
  EXPECT_LT(root->geometric_error, 1.01 * span);
}

TEST(TileTree, LeavesKeepTheirContent) {
  std::vector<TileContent> contents = district(1, 1);
  Result<TilesetNode> root = build_tile_tree(contents);
  ASSERT_TRUE(root.ok());
  ASSERT_EQ(root->children.size(), 3u);         // a building and two remainder tiles
  const TilesetNode& leaf = root->children[0];  // "buildings/..." sorts first
  const TileContent& c = contents[0];
  EXPECT_EQ(leaf.content_uri, c.uri);
  EXPECT_EQ(*leaf.transform, c.transform);
  EXPECT_EQ(leaf.geometric_error, 0.0);
  EXPECT_EQ(root->children[1].geometric_error, 0.5);
  EXPECT_EQ(root->children[2].geometric_error, 0.5);
  const std::array<double, 12>& b = leaf.bounding_volume.box;
  for (int i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(b[i], 0.5 * (c.box_min[i] + c.box_max[i]));
    for (int j = 0; j < 3; ++j)
      EXPECT_DOUBLE_EQ(b[3 + 3 * i + j], i == j ? 0.5 * (c.box_max[i] - c.box_min[i]) : 0.0);
  }
}

TEST(TileTree, OrderOfTheContentsDoesNotMatter) {
  std::vector<TileContent> contents = district(6, 6);
  Result<TilesetNode> a = build_tile_tree(contents);
  std::reverse(contents.begin(), contents.end());
  std::rotate(contents.begin(), contents.begin() + 7, contents.end());
  Result<TilesetNode> b = build_tile_tree(contents);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
}

TEST(TileTree, ContentsAtOnePointStopTheSplitting) {
  std::vector<TileContent> contents(20, district(1, 1)[0]);
  for (size_t i = 0; i < contents.size(); ++i) {
    contents[i].uri = "b";
    contents[i].uri += std::to_string(i);
    contents[i].uri += ".glb";
  }
  Result<TilesetNode> root = build_tile_tree(contents);
  ASSERT_TRUE(root.ok());
  EXPECT_EQ(root->children.size(), 20u);
}

TEST(TileTree, BadContentsAreErrors) {
  const Result<TilesetNode> none = build_tile_tree({});
  EXPECT_FALSE(none.ok());
  EXPECT_TRUE(testing::has_error(none.diagnostics, "", 0, "a tileset needs at least one content"));
  std::vector<TileContent> contents = district(2, 1);
  contents[1].uri = contents[0].uri;
  contents[2].box_min[1] = std::nan("");
  Result<TilesetNode> r = build_tile_tree(contents);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.error_count(), 2u);
  EXPECT_TRUE(
      testing::has_error(r.diagnostics, "", 0, "content 1 'buildings/b100.glb': uri repeated"));
  EXPECT_TRUE(testing::has_error(r.diagnostics, "", 0,
                                 "content 2 'remainder/Tile_+000_+000.glb': a number in its box, "
                                 "transform or error is not finite"));
}

// Planned positions: 7 x 5 lots on a 32 m grid and two remainder tiles.
std::vector<PlannedContent> planned_district() {
  std::vector<PlannedContent> out;
  for (const TileContent& c : district(7, 5)) {
    PlannedContent p;
    p.uri = c.uri;
    p.x = c.transform[12];  // any plane will do for the plan: ECEF x, y here
    p.y = c.transform[13];
    out.push_back(p);
  }
  return out;
}

TEST(TilePlan, EveryContentHangsFromOneTileOfAtMostTheLimit) {
  TileTreeOptions options;
  options.max_leaves_per_tile = 4;
  Result<TilePlan> plan = plan_tile_tree(planned_district(), options);
  ASSERT_TRUE(plan.ok());
  ASSERT_EQ(plan->contents.size(), 37u);
  std::vector<int> seen(37, 0);
  std::set<std::string> names;
  for (size_t n = 0; n < plan->nodes.size(); ++n) {
    const TilePlanNode& t = plan->nodes[n];
    EXPECT_TRUE(names.insert(t.name).second) << t.name;
    EXPECT_LE(t.contents.size(), 4u) << t.name;
    EXPECT_GE(t.contents.size() + t.children.size(), 2u) << t.name;  // no chains
    for (size_t k : t.contents) {
      ++seen[k];
      EXPECT_EQ(plan->node_of_content[k], static_cast<int>(n));
    }
    for (size_t c : t.children) {
      EXPECT_GT(c, n);  // parents first
      EXPECT_EQ(plan->nodes[c].parent, static_cast<int>(n));
      EXPECT_EQ(plan->nodes[c].name.rfind(t.name, 0), 0u) << plan->nodes[c].name;
    }
  }
  EXPECT_EQ(plan->nodes[0].name, "r");
  EXPECT_EQ(plan->nodes[0].parent, -1);
  for (int k = 0; k < 37; ++k)
    EXPECT_EQ(seen[k], 1) << k;
  EXPECT_GT(plan->nodes.size(), 9u);  // 37 contents, 4 a tile: a real hierarchy
}

TEST(TilePlan, TheOrderOfTheContentsDoesNotMatter) {
  std::vector<PlannedContent> contents = planned_district();
  Result<TilePlan> a = plan_tile_tree(contents);
  std::reverse(contents.begin(), contents.end());
  Result<TilePlan> b = plan_tile_tree(contents);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a->nodes.size(), b->nodes.size());
  for (size_t n = 0; n < a->nodes.size(); ++n) {
    EXPECT_EQ(a->nodes[n].name, b->nodes[n].name);
    EXPECT_EQ(a->nodes[n].contents, b->nodes[n].contents);
    EXPECT_EQ(a->nodes[n].children, b->nodes[n].children);
  }
}

TEST(TilePlan, BadContentsAreErrors) {
  EXPECT_TRUE(testing::has_error(plan_tile_tree({}).diagnostics, "", 0, "at least one content"));
  EXPECT_TRUE(testing::has_error(plan_tile_tree({{"a.glb", 0, 0}, {"a.glb", 1, 1}}).diagnostics, "",
                                 0, "content 'a.glb': uri repeated"));
  EXPECT_TRUE(testing::has_error(plan_tile_tree({{"a.glb", std::nan(""), 0}}).diagnostics, "", 0,
                                 "content 'a.glb': its planned position is not finite"));
}

// Every inner tile given a content (a level of detail at its first content's place), and
// one building not written.
TEST(TileTree, LevelsOfDetailReplaceTheirChildrenInTheirOwnFrames) {
  const std::vector<TileContent> contents = district(7, 5);
  TileTreeOptions options;
  options.max_leaves_per_tile = 4;
  Result<TilePlan> plan = plan_tile_tree(planned_district(), options);
  ASSERT_TRUE(plan.ok());
  std::map<std::string, TileContent> leaves;
  for (const TileContent& c : contents)
    leaves.emplace(c.uri, c);
  leaves.erase("buildings/b100.glb");
  std::vector<std::optional<TileContent>> levels(plan->nodes.size());
  std::map<std::string, double> error_of;
  for (size_t n = 0; n < plan->nodes.size(); ++n) {
    // Coarser towards the root: the error grows with the tile's depth from the leaves.
    TileContent c = contents[n % contents.size()];
    c.uri = "lod/" + plan->nodes[n].name + ".glb";
    c.geometric_error = 10.0 / static_cast<double>(plan->nodes[n].name.size());
    error_of[c.uri] = c.geometric_error;
    levels[n] = c;
  }
  Result<TilesetNode> root = build_tile_tree(*plan, leaves, levels);
  ASSERT_TRUE(root.ok());
  size_t leaves_seen = 0, levels_seen = 0;
  std::map<std::string, const TileContent*> by_uri;
  for (const auto& [uri, c] : leaves)
    by_uri[uri] = &c;
  for (const auto& c : levels)
    by_uri[c->uri] = &*c;
  // Transforms compound down the tree: each content lands where its own frame says.
  std::function<void(const TilesetNode&, const std::array<double, 16>&)> walk =
      [&](const TilesetNode& t, const std::array<double, 16>& above) {
        std::array<double, 16> frame = above;
        if (t.transform) {
          for (int col = 0; col < 4; ++col) {
            for (int row = 0; row < 4; ++row) {
              double v = 0;
              for (int k = 0; k < 4; ++k)
                v += above[k * 4 + row] * (*t.transform)[col * 4 + k];
              frame[col * 4 + row] = v;
            }
          }
        }
        ASSERT_FALSE(t.content_uri.empty());
        const TileContent& c = *by_uri.at(t.content_uri);
        for (int k = 0; k < 16; ++k)
          EXPECT_NEAR(frame[k], c.transform[k], 1e-6 * std::max(1.0, std::abs(c.transform[k])));
        if (t.children.empty()) {
          ++leaves_seen;
          EXPECT_EQ(t.geometric_error, c.geometric_error);
        } else {
          ++levels_seen;
          EXPECT_EQ(t.refine, TileRefine::Replace);
          EXPECT_GE(t.geometric_error, error_of.at(t.content_uri));
          for (const TilesetNode& child : t.children)
            EXPECT_LE(child.geometric_error, t.geometric_error);
        }
        for (const TilesetNode& child : t.children)
          walk(child, frame);
      };
  walk(*root, {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1});
  EXPECT_EQ(leaves_seen, 36u);  // b100 left out
  EXPECT_EQ(levels_seen, plan->nodes.size());
  EXPECT_GE(tileset_geometric_error(*root), root->geometric_error);
}

TEST(TileTree, TilesWithNothingUnderThemAreLeftOut) {
  TileTreeOptions options;
  options.max_leaves_per_tile = 4;
  Result<TilePlan> plan = plan_tile_tree(planned_district(), options);
  ASSERT_TRUE(plan.ok());
  // Only the contents of the first inner tile that has some, and no levels.
  std::map<std::string, TileContent> leaves;
  const std::vector<TileContent> contents = district(7, 5);
  size_t kept_node = 0;
  for (size_t n = 1; n < plan->nodes.size() && kept_node == 0; ++n) {
    if (!plan->nodes[n].contents.empty() && plan->nodes[n].children.empty()) kept_node = n;
  }
  ASSERT_NE(kept_node, 0u);
  for (size_t k : plan->nodes[kept_node].contents) {
    for (const TileContent& c : contents) {
      if (c.uri == plan->contents[k].uri) leaves.emplace(c.uri, c);
    }
  }
  Result<TilesetNode> root =
      build_tile_tree(*plan, leaves, std::vector<std::optional<TileContent>>(plan->nodes.size()));
  ASSERT_TRUE(root.ok());
  size_t count = 0;
  std::function<void(const TilesetNode&)> walk = [&](const TilesetNode& t) {
    if (t.children.empty()) ++count;
    EXPECT_TRUE(!t.children.empty() || !t.content_uri.empty());
    for (const TilesetNode& c : t.children)
      walk(c);
  };
  walk(*root);
  EXPECT_EQ(count, leaves.size());
  EXPECT_TRUE(testing::has_error(
      build_tile_tree(*plan, {}, std::vector<std::optional<TileContent>>(plan->nodes.size()))
          .diagnostics,
      "", 0, "none of the planned contents was written"));
}

}  // namespace
}  // namespace semanticmesh::tiling
