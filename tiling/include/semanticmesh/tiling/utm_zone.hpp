#pragma once
// The projected CRS a place is usually mapped in when nobody says which: its UTM zone
// (WGS84, EPSG:326zz north / 327zz south), with the zone exceptions of southern Norway
// and Svalbard, and UPS near the poles (EPSG:32661 / 32761). For 3D Tiles input, whose
// ECEF coordinates must become a projected frame before buildings can be cut out.
// Thread safety: a pure function.

#include "semanticmesh/core/frame.hpp"
#include "semanticmesh/tiling/geodesy.hpp"

namespace semanticmesh::tiling {

Crs utm_zone_crs(const Geodetic& place);

}  // namespace semanticmesh::tiling
