#pragma once
// From tiles to building meshes (`semanticmesh split`, and the district job): each face of
// a tile goes to the building whose footprint holds it, or to the tile's remainder
// (terrain, trees, everything else). Faces are not cut, so every face - and its area -
// ends up in exactly one output. A building is assembled from the pieces its tiles gave
// it, welded along the tile seams, as soon as the last tile under its footprint is in.
// The caller reads the files (io) and drives the Splitter tile by tile, in visit_order().
// Thread safety: a Splitter is used from one thread at a time.

#include <memory>
#include <string>
#include <vector>

#include "semanticmesh/core/footprint.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::tiling {

struct SplitOptions {
  // Metres a face's centroid may lie outside its footprint (façade noise, eaves) and
  // still belong to it.
  double tolerance = 0.5;
  // A connected piece of a tile whose area lies at least this share in one footprint goes
  // to that building whole, or at least this share outside every footprint goes to the
  // remainder whole: a tree touching a wall stays a tree, a bulge stays on its building.
  // Pieces in between are split face by face where they cover their footprint (a
  // continuous skin of ground and buildings): a footprint takes its part of such a piece
  // when that part's plan area is at least `skin_cover` of the footprint's; smaller parts
  // (a tree crown poking into a façade) stay with the rest of their piece.
  double piece_share = 0.9;
  double skin_cover = 0.25;
  // Metres: vertices of different tiles closer than this are merged (the seams).
  double weld_tolerance = 1e-3;
};

// A tile's extent in the tile set's coordinates (origin subtracted), e.g. from a scan of
// its vertices.
struct TileExtent {
  std::string name;
  Point2 lo{0, 0}, hi{0, 0};
};

struct TileAccount {
  std::string name;
  size_t faces_in = 0, faces_to_buildings = 0, faces_to_remainder = 0;
  double area_in = 0, area_to_buildings = 0, area_to_remainder = 0;
  size_t pieces = 0, pieces_split = 0;  // connected pieces; those split face by face
};

struct SplitBuilding {
  std::string id;  // the footprint's
  // In the building's own frame: the tile set's CRS, origin at the footprint's centroid
  // rounded to the metre (z 0), so coordinates stay small and exact.
  MeshSoup mesh;
  std::vector<std::string> tiles;  // tiles that gave it faces, in the order they came
  size_t faces = 0;
  double area = 0;
  size_t seam_vertices_welded = 0;
  size_t faces_collapsed = 0;  // faces the weld made degenerate, dropped
  bool complete = true;        // false: released by finish() with tiles still missing
};

struct TileOutput {
  TileAccount account;
  MeshSoup remainder;  // in the tile set's frame
  std::vector<SplitBuilding> released;
};

class Splitter {
 public:
  // `frame`: the tile set's; `footprints`: already in it (footprints_in_frame).
  Splitter(const LocalFrame& frame, std::vector<Footprint> footprints,
           std::vector<TileExtent> tiles, const SplitOptions& options = {});
  Splitter(Splitter&&) noexcept;
  Splitter& operator=(Splitter&&) noexcept;
  ~Splitter();

  // Tile indices in an order that keeps few buildings waiting: rows of tiles swept across
  // the tile set's shorter side, each row in the opposite direction of the last
  // (boustrophedon), so only buildings on the edge of the current row wait.
  std::vector<size_t> visit_order() const;
  // Splits tile `tile` (its mesh in the tile set's frame). Each tile once.
  TileOutput add_tile(size_t tile, const MeshSoup& mesh);
  // A tile not read (a resumed run that needs nothing from it, or one that failed to
  // load): buildings that waited only for it are released, marked incomplete.
  std::vector<SplitBuilding> skip_tile(size_t tile);
  // A tile that will be added but was read only in part (its file cut short): every
  // building on it is released marked incomplete. Before add_tile.
  void mark_incomplete(size_t tile);
  // Releases the buildings still waiting (tiles never added), marked incomplete.
  std::vector<SplitBuilding> finish();

  // Footprints (indices into the footprints given) whose box meets the tile's extent.
  const std::vector<int32_t>& footprints_of_tile(size_t tile) const;
  size_t waiting() const;      // buildings holding pieces until more tiles come
  size_t max_waiting() const;  // the most that ever waited at once
  // Footprints that no tile gave a face (known once every tile under them is in).
  std::vector<std::string> empty_footprints() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace semanticmesh::tiling
