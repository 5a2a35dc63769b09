#pragma once
// The 3D Tiles hierarchy of a district: one leaf tile per content (a building's GLB, a
// remainder tile), under a quadtree of the contents' positions on the globe. Computes
// only; io::write_tileset_json writes it.
// Thread safety: a free function over its arguments.

#include <array>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/tileset_node.hpp"
#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::tiling {

struct TileContent {
  std::string uri;  // relative to tileset.json; unique
  // Axis-aligned bounds of the content in its own ENU frame (z up; its GLB holds the same
  // points in glTF's y-up axes, which 3D Tiles turns back).
  Vec3 box_min{0, 0, 0};
  Vec3 box_max{0, 0, 0};
  std::array<double, 16> transform{};  // that frame -> ECEF, column-major (EnuAnchor)
  double geometric_error = 0.0;        // metres; 0: the content is the full detail
};

struct TileTreeOptions {
  // A tile holds at most this many contents directly; more are split into quadrants.
  size_t max_leaves_per_tile = 8;
  // Quadtree levels at most: a guard against positions that never separate.
  int max_depth = 20;
};

// Leaves: `box` in the content's frame with its `transform`, its geometric error, its
// uri. Internal tiles: no content, a `region` holding every part of their children (the
// corners in geodetic coordinates, padded for the bulge of flat faces over the
// ellipsoid), a geometric error equal to the region's diagonal in metres, never less than
// a child's. Refine ADD throughout. The result depends on the contents, not on their
// order: quadrants go south-west, south-east, north-west, north-east, leaves of a tile by
// uri. Errors: no contents, an empty or repeated uri, a non-finite number, min > max.
// A district across the antimeridian is not handled (regions would wrap).
Result<TilesetNode> build_tile_tree(const std::vector<TileContent>& contents,
                                    const TileTreeOptions& options = {});

}  // namespace semanticmesh::tiling
