#pragma once
// The datum of a tile set's heights. 3D Tiles wants heights above the WGS84 ellipsoid;
// photogrammetry mostly delivers them above a geoid (EGM96, a national height system),
// tens of metres apart. A CRS that says its heights (a compound CRS: EPSG:7415, RD New +
// NAP; EPSG:32650+5773) is converted through PROJ with the geoid model it names; one that
// does not says nothing of them and they are taken as ellipsoidal - unless the user names
// their geoid (`--geoid`), which makes the CRS compound.
// Thread safety: free functions.

#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/frame.hpp"

namespace semanticmesh::tiling {

// Whether the CRS says the datum of its heights (PROJ sees a compound CRS). False for
// ENU frames and for CRSs PROJ does not know.
bool has_vertical_datum(const Crs& crs);

// `crs` whose heights are above the geoid `geoid` names:
// - "egm96", "egm2008": EPSG:5773, EPSG:3855 (the grids PROJ needs for them: Debian's
//   proj-data ships EGM96's);
// - "EPSG:<code>" of a vertical CRS;
// - a geoid grid file PROJ reads (GTX, GeoTIFF), as heights above the geoid it gives.
// An EPSG CRS gets `vertical_epsg` ("EPSG:32650+5773"); a WKT one, or any CRS with a grid
// file, becomes a compound WKT. Errors: the CRS already says its heights, an ENU frame
// (its heights are ellipsoidal by definition), a CRS or code PROJ does not know, a code
// that is not a vertical CRS, a grid file that is not there.
Result<Crs> with_geoid(const Crs& crs, std::string_view geoid);

}  // namespace semanticmesh::tiling
