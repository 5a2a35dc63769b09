#include "crs_known.hpp"

#include <ogr_spatialref.h>

#include "gdal_errors.hpp"

namespace semanticmesh::io::detail {

std::string unknown_crs_problem(const Crs& crs) {
  if (crs.kind == Crs::Kind::Enu) return {};
  GdalErrors errors;  // PROJ's "crs not found" goes into the message, not to stderr
  OGRSpatialReference ref;
  const std::string definition = to_string(crs);
  if (ref.SetFromUserInput(definition.c_str()) == OGRERR_NONE) return {};
  std::string m = "PROJ does not know the CRS '";
  m += definition.substr(0, 80);
  m += "' (";
  m += errors.last("not in its database");
  m += "); give an EPSG code PROJ has, ENU:lat,lon or a WKT it parses";
  return m;
}

}  // namespace semanticmesh::io::detail
