#pragma once
// One tile of a 3D Tiles tileset as plain values. tiling computes the hierarchy and io
// writes tileset.json; neither may know the other, so the type they share lives here.

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace semanticmesh {

struct TileBoundingVolume {
  enum class Kind { Box, Region };
  Kind kind = Kind::Box;
  // Box: centre, then the x, y and z half-axis vectors, in the tile's frame (after its
  // transform and those of its ancestors).
  std::array<double, 12> box{};
  // Region: west, south, east, north (radians, WGS84 geodetic), minimum and maximum
  // height (metres above the ellipsoid). Regions ignore every transform.
  std::array<double, 6> region{};

  bool operator==(const TileBoundingVolume&) const = default;
};

enum class TileRefine { Add, Replace };

struct TilesetNode {
  TileBoundingVolume bounding_volume;
  double geometric_error = 0.0;  // metres
  TileRefine refine = TileRefine::Add;
  // 4x4 column-major, from this tile's frame to its parent's (to ECEF at the root).
  std::optional<std::array<double, 16>> transform;
  std::string content_uri;  // relative to tileset.json; empty: the tile has no content
  std::vector<TilesetNode> children;

  bool operator==(const TilesetNode&) const = default;
};

}  // namespace semanticmesh
