#pragma once
// One building as a CityJSON 2.0 document (issue 25, first step): a `Building` whose LOD3
// MultiSurface carries the semantic surfaces - WallSurface, RoofSurface, GroundSurface,
// and Window and Door surfaces with `parent` set to the wall they sit in - and each
// balcony as a `BuildingInstallation` child with its own geometry. Vertices are integers
// under `transform` (scale and translate), so coordinates keep `scale` metres exactly;
// vertices equal after that are one. Not yet: appearances (textures), CityJSONSeq.
// Thread safety: free functions over their arguments; safe to call concurrently.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::io {

struct CityJsonOptions {
  std::string building_id;       // required: the Building's key
  std::string reference_system;  // metadata.referenceSystem, e.g. an EPSG URL; "" for none
  Vec3 origin{0, 0, 0};          // added to the soup's positions (its frame's origin)
  double scale = 0.001;          // metres a vertex integer step stands for
  // Group name -> library component ("window_0007" -> "window"), kept as an attribute.
  std::map<std::string, std::string> component_of_group;
};

// metadata.referenceSystem for a CRS written as EPSG:n ("https://www.opengis.net/def/crs/
// EPSG/0/n") or as a compound EPSG:h+v, heights with a datum (OGC's crs-compound URL of
// the two). Nothing for anything else (WKT, ENU:lat,lon): CityJSON names CRSs by URL only.
std::optional<std::string> cityjson_reference_system(std::string_view crs);

// The document as JSON text. Errors: an empty building id, a scale that is not above 0,
// non-finite positions, no face left with three distinct vertices after the transform.
// Faces that collapse under the transform are dropped, counted in a warning.
Result<std::string> cityjson_text(const MeshSoup& soup, const CityJsonOptions& options);

// The same written to `path` through "<path>.part": all or nothing.
Diagnostics write_cityjson(const MeshSoup& soup, const std::filesystem::path& path,
                           const CityJsonOptions& options);

}  // namespace semanticmesh::io
