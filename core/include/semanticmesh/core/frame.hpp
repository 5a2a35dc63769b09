#pragma once
// A local frame: the CRS the coordinates are in, as given (EPSG code, ENU:lat,lon or
// WKT), plus an origin subtracted from every coordinate, so meshes stay in small numbers
// and float32 outputs keep millimetres.

#include <array>
#include <string>
#include <string_view>

#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/core/vec.hpp"

namespace semanticmesh {

struct Crs {
  enum class Kind { Epsg, Enu, Wkt };
  Kind kind = Kind::Epsg;
  int epsg = 0;                 // Kind::Epsg
  int vertical_epsg = 0;        // Kind::Epsg: the heights' CRS ("EPSG:32650+5773"), 0: none
  double lat = 0.0, lon = 0.0;  // Kind::Enu: tangent point, degrees
  std::string wkt;              // Kind::Wkt

  bool operator==(const Crs&) const = default;
};

struct LocalFrame {
  Crs crs;
  Vec3 origin{0.0, 0.0, 0.0};

  bool operator==(const LocalFrame&) const = default;
};

// "EPSG:32650", "epsg:4326", "EPSG:32650+5773" (a horizontal and a vertical CRS, as PROJ
// writes a compound one), "ENU:48.77,2.29", or a WKT string (starts with a WKT keyword
// such as PROJCS[, GEOGCS[, PROJCRS[, GEOGCRS[, COMPOUNDCRS[).
Result<Crs> parse_crs(std::string_view text);
// Inverse of parse_crs for Epsg and Enu; the WKT itself for Wkt.
std::string to_string(const Crs& crs);

// "x,y,z" (commas and/or spaces). Exactly three finite numbers.
Result<Vec3> parse_origin(std::string_view text);
// Shortest text that reads back to the same doubles: "x,y,z".
std::string to_string(const Vec3& origin);

}  // namespace semanticmesh
