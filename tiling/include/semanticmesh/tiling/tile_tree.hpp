#pragma once
// The 3D Tiles hierarchy of a district: one leaf tile per content (a building's GLB, a
// remainder tile), under a quadtree of the contents' positions on the globe. Computes
// only; io::write_tileset_json writes it.
// Thread safety: a free function over its arguments.

#include <array>
#include <map>
#include <optional>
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

// Where a content will lie, known before it is written (a building's footprint, a
// tile's extent): the quadtree is planned from these, so that a parent's content can be
// made as soon as its children are written.
struct PlannedContent {
  std::string uri;      // unique
  double x = 0, y = 0;  // in the district's plane, metres (a projected or ENU frame)
};

struct TilePlanNode {
  // "r" for the root, then the quadrant digits (0 south-west, 1 south-east, 2 north-west,
  // 3 north-east) of the cells on the way down: unique, and a stable file name.
  std::string name;
  std::vector<size_t> contents;  // leaves right under it (indices into plan.contents), by uri
  std::vector<size_t> children;  // inner tiles under it (indices into plan.nodes)
  int parent = -1;               // index into plan.nodes; -1 for the root
};

struct TilePlan {
  std::vector<PlannedContent> contents;  // by uri
  std::vector<TilePlanNode> nodes;       // the root first; parents before their children
  std::vector<int> node_of_content;      // the inner tile each content hangs from
};

// The quadtree over the planned positions: a tile holds at most max_leaves_per_tile
// contents directly, more are split into quadrants (a quadrant of one content gives a
// leaf, not a tile; a chain of one occupied quadrant gives no tiles). Depends on the
// contents, not on their order. Errors: no contents, an empty or repeated uri, a
// non-finite position.
Result<TilePlan> plan_tile_tree(std::vector<PlannedContent> contents,
                                const TileTreeOptions& options = {});

// The tileset's tree over a plan and what was written of it. `leaves`: the written
// contents by uri (a planned content not among them was not written: left out);
// `node_contents`: per plan node, the content made for it (a level of detail), if any.
// Leaves: `box` in the content's frame with its `transform`, its geometric error, its
// uri. Inner tiles: a `region` holding their content and every part of their children
// (the corners in geodetic coordinates, padded for the bulge of flat faces over the
// ellipsoid); with content, refine REPLACE and the content's geometric error (never less
// than a child's); without, refine ADD and the region's diagonal in metres (never less
// than a child's, never more than the parent's). Tiles with nothing under them are left
// out. Errors: a content with an empty uri, a non-finite number, min > max; no content
// at all. A district across the antimeridian is not handled (regions would wrap).
Result<TilesetNode> build_tile_tree(const TilePlan& plan,
                                    const std::map<std::string, TileContent>& leaves,
                                    const std::vector<std::optional<TileContent>>& node_contents);

// The same for contents without levels of detail, planned from their box centres in a
// plane tangent at the middle of the district: every inner tile without content.
Result<TilesetNode> build_tile_tree(const std::vector<TileContent>& contents,
                                    const TileTreeOptions& options = {});

// The tileset's own geometricError (the error when none of it is drawn): the root
// region's diagonal in metres, or the root's error when larger.
double tileset_geometric_error(const TilesetNode& root);

}  // namespace semanticmesh::tiling
