#pragma once
// The tile set of the district (internal to synth): per tile, the terrain (with holes
// under the buildings), the trees and every building that reaches into it, cut at the
// tile's border as an exporter cuts it (triangles split, texture coordinates
// interpolated), with one texture atlas per tile.

#include <string>
#include <vector>

#include "layout.hpp"
#include "semanticmesh/core/image.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::synth::detail {

struct TileIndex {
  int ix = 0, iy = 0;
  std::string name() const;  // "Tile_+001_-002"
};

std::vector<TileIndex> tiles_of(const Extent& extent, double tile_size);
// Indices of the buildings whose geometry (with trees) may reach into the tile.
std::vector<int> buildings_near(const std::vector<BuildingPlan>& plans, const TileIndex& t,
                                double tile_size);

struct TileContent {
  MeshSoup mesh;  // district-local coordinates, one material (the tile's texture)
  ImageRgb texture;
  std::vector<int> buildings;  // buildings with at least one face in the tile
};

TileContent make_tile(const TileIndex& t, double tile_size, const std::vector<BuildingPlan>& plans,
                      uint64_t seed);

// A tree that touches the building's first wall, or an empty mesh (most buildings have none).
MeshSoup tree_for(const BuildingPlan& plan, uint64_t seed);

}  // namespace semanticmesh::synth::detail
