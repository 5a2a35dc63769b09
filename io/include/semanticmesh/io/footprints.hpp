#pragma once
// Building footprints from GIS vector files, through GDAL/OGR: any vector source OGR
// reads (GeoPackage, GeoJSON, Shapefile, ...) in, GeoPackage out.
//
// Read: one footprint per feature. id from `id_field` (a string or integer field;
// integers as decimal text), `height` (a number field, optional; NaN when absent or
// null), `facade_kind` (a string field, optional). Polygon and MultiPolygon geometries
// (2.5D ones flattened); features with other geometries, no geometry, an empty or
// duplicate id, non-finite coordinates or a ring with fewer than 3 distinct points are
// skipped with a warning and listed in FootprintSet::skipped. A geometry OGR (GEOS) finds invalid -
// a self-intersecting ring such as a bow-tie, a hole outside or across its shell, overlapping
// parts, a ring of zero area - is repaired with MakeValid (STRUCTURE method: parts unioned, holes
// subtracted; Buffer(0) where MakeValid is unavailable) and only its polygonal parts
// are kept, with a warning naming the feature, GEOS's reason and the repair; when
// nothing polygonal is left (a ring collapsed to a line) the feature is skipped with a
// warning. Without GEOS in GDAL nothing is checked (a warning says so) and rings of zero
// area are skipped. Rings, repaired ones too, come open (no repeated closing point),
// outer rings counter-clockwise, holes clockwise (re-oriented where the file has them
// otherwise, keeping the first point first). x is easting / longitude whatever the CRS's
// official axis order. The CRS is the layer's: EPSG when OGR identifies a code, else
// its WKT2; no CRS in the file: FootprintSet::crs is empty.
//
// Write: a GeoPackage with one layer: fields id (String), height (Real, null for NaN),
// facade_kind (String, null when empty), geometry Polygon when every footprint has one
// polygon, else MultiPolygon. Rings are written closed. Coordinates are stored as
// doubles: a write -> read round trip is bit-exact.
// Thread safety: safe to call concurrently (GDAL handles, error handlers and config
// options used here are per call or per thread).

#include <filesystem>
#include <string>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/footprint.hpp"

namespace semanticmesh::io {

struct FootprintReadOptions {
  std::string id_field = "id";  // matched case-insensitively, as OGR does
  std::string layer;            // empty: the first layer
};

// Errors: the file cannot be opened as a vector source (GDAL's reason), the layer is
// missing (the message lists the layers there are), the id field is missing (the message
// lists the fields there are) or is neither string nor integer.
Result<FootprintSet> read_footprints(const std::filesystem::path& path,
                                     const FootprintReadOptions& options = {});

// Overwrites `gpkg`; writes to "<gpkg>.part" first and renames it when complete, so a
// failed write leaves nothing. Errors, nothing written: an ENU CRS (not supported yet:
// give footprints in an EPSG or WKT CRS), a CRS GDAL does not know, an empty or duplicate
// id, a ring with fewer than 3 points or non-finite coordinates. Output is as
// deterministic as GDAL allows: the GeoPackage's last_change timestamp is fixed
// (1970-01-01), so the same set gives the same bytes with the same GDAL version.
Diagnostics write_footprints(const std::filesystem::path& gpkg, const FootprintSet& set,
                             const std::string& layer_name = "footprints");

}  // namespace semanticmesh::io
