#include "semanticmesh/tiling/utm_zone.hpp"

#include <GeographicLib/UTMUPS.hpp>

namespace semanticmesh::tiling {

Crs utm_zone_crs(const Geodetic& place) {
  // GeographicLib knows the zone exceptions (32V, 31X-37X) and where UPS takes over.
  const int zone = GeographicLib::UTMUPS::StandardZone(place.lat, place.lon);
  const bool north = place.lat >= 0;
  Crs crs;
  crs.kind = Crs::Kind::Epsg;
  if (zone == GeographicLib::UTMUPS::UPS)
    crs.epsg = north ? 32661 : 32761;
  else
    crs.epsg = (north ? 32600 : 32700) + zone;
  return crs;
}

}  // namespace semanticmesh::tiling
