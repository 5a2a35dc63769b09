#include "semanticmesh/tiling/vertical_datum.hpp"

#include <cpl_conv.h>
#include <ogr_spatialref.h>

#include <cctype>
#include <charconv>
#include <filesystem>
#include <string>

#include "quiet_gdal.hpp"
#include "semanticmesh/core/text.hpp"

namespace semanticmesh::tiling {
namespace {

using detail::QuietGdal;

bool known(const Crs& crs, OGRSpatialReference& srs) {
  if (crs.kind == Crs::Kind::Enu) return false;
  return srs.SetFromUserInput(to_string(crs).c_str()) == OGRERR_NONE;
}

std::string single_line_wkt(const OGRSpatialReference& srs) {
  const char* options[] = {"FORMAT=WKT2_2019", "MULTILINE=NO", nullptr};
  char* text = nullptr;
  if (srs.exportToWkt(&text, options) != OGRERR_NONE) {
    CPLFree(text);
    return {};
  }
  std::string wkt(text);
  CPLFree(text);
  return wkt;
}

Result<Crs> wkt_crs(const OGRSpatialReference& srs, const std::string& what) {
  Crs out;
  out.kind = Crs::Kind::Wkt;
  out.wkt = single_line_wkt(srs);
  if (out.wkt.empty()) return make_error<Crs>("", 0, "PROJ cannot write " + what + " as WKT");
  return make_result(std::move(out), {});
}

// The vertical EPSG code `geoid` names, 0 when it names none.
int vertical_code(std::string_view geoid) {
  std::string g(trim(geoid));
  for (char& c : g)
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (g == "egm96") return 5773;
  if (g == "egm2008" || g == "egm08") return 3855;
  if (g.rfind("epsg:", 0) != 0) return 0;
  int code = 0;
  const char* first = g.data() + 5;
  auto [ptr, ec] = std::from_chars(first, g.data() + g.size(), code);
  return ec == std::errc() && ptr == g.data() + g.size() && code > 0 ? code : -1;
}

}  // namespace

bool has_vertical_datum(const Crs& crs) {
  QuietGdal quiet;
  OGRSpatialReference srs;
  return known(crs, srs) && srs.IsCompound();
}

Result<Crs> with_geoid(const Crs& crs, std::string_view geoid) {
  QuietGdal quiet;
  const std::string shown = to_string(crs).substr(0, 80);
  if (crs.kind == Crs::Kind::Enu) {
    return make_error<Crs>("", 0,
                           "--geoid does not apply to an ENU frame (" + shown +
                               "): its heights are above the WGS84 ellipsoid by definition");
  }
  OGRSpatialReference horizontal;
  if (!known(crs, horizontal))
    return make_error<Crs>("", 0, "PROJ does not know the CRS '" + shown + "'");
  if (horizontal.IsCompound()) {
    return make_error<Crs>("", 0,
                           "the CRS '" + shown +
                               "' already says what its heights are above (it is compound): "
                               "drop --geoid, PROJ converts them");
  }
  const int code = vertical_code(geoid);
  if (code < 0) {
    return make_error<Crs>("", 0,
                           "invalid vertical CRS '" + std::string(geoid) +
                               "': expected egm96, egm2008, EPSG:<code of a vertical CRS> or "
                               "a geoid grid file");
  }
  if (code > 0) {
    OGRSpatialReference vertical;
    if (vertical.importFromEPSG(code) != OGRERR_NONE || !vertical.IsVertical()) {
      return make_error<Crs>("", 0,
                             "EPSG:" + std::to_string(code) +
                                 " is not a vertical CRS PROJ knows (EGM96 heights are "
                                 "EPSG:5773, EGM2008 EPSG:3855)");
    }
    if (crs.kind == Crs::Kind::Epsg) {
      Crs out = crs;
      out.vertical_epsg = code;
      return make_result(std::move(out), {});
    }
    OGRSpatialReference compound;
    compound.SetCompoundCS((std::string(horizontal.GetName()) + " + " + vertical.GetName()).c_str(),
                           &horizontal, &vertical);
    return wkt_crs(compound, "the compound CRS");
  }
  // A grid file: PROJ's own way of naming one for a CRS is +geoidgrids.
  std::error_code ec;
  const std::filesystem::path grid = std::filesystem::absolute(std::string(trim(geoid)), ec);
  if (ec || !std::filesystem::is_regular_file(grid, ec)) {
    return make_error<Crs>("", 0,
                           "no geoid grid file '" + std::string(geoid) +
                               "' (name egm96 or egm2008, a vertical CRS as EPSG:<code>, or a "
                               "GTX/GeoTIFF grid PROJ reads)");
  }
  char* proj4 = nullptr;
  if (horizontal.exportToProj4(&proj4) != OGRERR_NONE) {
    CPLFree(proj4);
    return make_error<Crs>("", 0, "PROJ cannot combine '" + shown + "' with a geoid grid");
  }
  const std::string definition =
      std::string(proj4) + " +geoidgrids=" + grid.string() + " +vunits=m +type=crs";
  CPLFree(proj4);
  OGRSpatialReference with_grid;
  if (with_grid.SetFromUserInput(definition.c_str()) != OGRERR_NONE)
    return make_error<Crs>("", 0, "PROJ cannot combine '" + shown + "' with " + grid.string());
  return wkt_crs(with_grid, "the CRS with its geoid grid");
}

}  // namespace semanticmesh::tiling
