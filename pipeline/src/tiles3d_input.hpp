#pragma once
// A 3D Tiles set as the district job reads it (internal to pipeline): its ECEF contents
// brought into a projected working frame - the user's --srs/--origin, else the UTM zone
// of the set's centre with that centre, in whole metres, as origin - and each content's
// extent in that frame from its bounding volume, so no content is read to plan the job.

#include <optional>
#include <string>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/io/tiles3d.hpp"
#include "semanticmesh/io/tileset.hpp"

namespace semanticmesh::pipeline {

struct Tiles3dInput {
  io::TileSetLayout layout;                  // format Tiles3d; a tile per chosen content
  std::vector<io::Tiles3dContent> contents;  // per tile of the layout
  std::vector<Bounds> extents;               // per tile: its bounding volume in the frame
};

// `srs`/`origin` as given (empty: chosen as above). Errors: the tree's, a bad --srs or
// --origin, a bounding volume PROJ cannot bring into the frame.
Result<Tiles3dInput> open_tiles3d_input(const std::filesystem::path& tileset,
                                        const io::Tiles3dReadOptions& options,
                                        const std::string& srs, const std::string& origin);

// The content's mesh in `frame` (ECEF -> frame CRS, minus the origin).
Result<MeshSoup> read_tiles3d_tile(const io::Tiles3dContent& content, const LocalFrame& frame);

}  // namespace semanticmesh::pipeline
