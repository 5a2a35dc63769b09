#include "semanticmesh/core/frame.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "semanticmesh/core/text.hpp"

namespace semanticmesh {
namespace {

bool starts_with_icase(std::string_view text, std::string_view prefix) {
  if (text.size() < prefix.size()) return false;
  for (size_t i = 0; i < prefix.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(text[i])) != prefix[i]) return false;
  }
  return true;
}

constexpr std::array<std::string_view, 9> kWktKeywords{"PROJCS[",   "GEOGCS[",      "GEOCCS[",
                                                       "COMPD_CS[", "PROJCRS[",     "GEOGCRS[",
                                                       "GEODCRS[",  "COMPOUNDCRS[", "BOUNDCRS["};

}  // namespace

Result<Crs> parse_crs(std::string_view text) {
  const std::string_view t = trim(text);
  const std::string shown(t.substr(0, 60));
  Crs crs;
  if (starts_with_icase(t, "EPSG:")) {
    const std::string_view codes = trim(t.substr(5));
    const size_t plus = codes.find('+');
    const auto code = [](std::string_view c, int& out) {
      c = trim(c);
      auto [ptr, ec] = std::from_chars(c.data(), c.data() + c.size(), out);
      return ec == std::errc() && ptr == c.data() + c.size() && out > 0;
    };
    if (!code(codes.substr(0, plus), crs.epsg) ||
        (plus != std::string_view::npos && !code(codes.substr(plus + 1), crs.vertical_epsg))) {
      return make_error<Crs>("", 0,
                             "invalid EPSG code in SRS '" + shown +
                                 "': expected EPSG:<positive integer>, e.g. EPSG:32650, or "
                                 "EPSG:<horizontal>+<vertical>, e.g. EPSG:32650+5773");
    }
    crs.kind = Crs::Kind::Epsg;
    return make_result(std::move(crs), {});
  }
  if (starts_with_icase(t, "ENU:")) {
    const auto parts = split(t.substr(4), ", \t");
    if (parts.size() != 2 || !parse_double(parts[0], crs.lat) || !parse_double(parts[1], crs.lon) ||
        !std::isfinite(crs.lat) || !std::isfinite(crs.lon) || std::abs(crs.lat) > 90.0 ||
        std::abs(crs.lon) > 180.0) {
      return make_error<Crs>("", 0,
                             "invalid ENU SRS '" + shown +
                                 "': expected ENU:<lat>,<lon> in degrees, e.g. "
                                 "ENU:48.7767,2.2994");
    }
    crs.kind = Crs::Kind::Enu;
    return make_result(std::move(crs), {});
  }
  for (const auto kw : kWktKeywords) {
    if (starts_with_icase(t, kw)) {
      crs.kind = Crs::Kind::Wkt;
      crs.wkt = std::string(t);
      return make_result(std::move(crs), {});
    }
  }
  return make_error<Crs>("", 0,
                         "unknown SRS '" + shown +
                             "': expected EPSG:<code>, ENU:<lat>,<lon> or a WKT "
                             "definition");
}

std::string to_string(const Crs& crs) {
  switch (crs.kind) {
    case Crs::Kind::Epsg: {
      std::string text = "EPSG:" + std::to_string(crs.epsg);
      if (crs.vertical_epsg > 0) text += '+' + std::to_string(crs.vertical_epsg);
      return text;
    }
    case Crs::Kind::Enu:
      return "ENU:" + format_double(crs.lat) + "," + format_double(crs.lon);
    case Crs::Kind::Wkt:
      return crs.wkt;
  }
  return {};
}

Result<std::array<double, 3>> parse_origin(std::string_view text) {
  const auto parts = split(text, ", \t");
  std::array<double, 3> origin{};
  bool ok = parts.size() == 3;
  for (size_t i = 0; ok && i < 3; ++i) {
    ok = parse_double(parts[i], origin[i]) && std::isfinite(origin[i]);
  }
  if (!ok) {
    return make_error<std::array<double, 3>>("", 0,
                                             "invalid origin '" +
                                                 std::string(trim(text).substr(0, 80)) +
                                                 "': expected three finite numbers x,y,z (got " +
                                                 std::to_string(parts.size()) + " values)");
  }
  return make_result(std::move(origin), {});
}

std::string to_string(const std::array<double, 3>& origin) {
  return format_double(origin[0]) + "," + format_double(origin[1]) + "," + format_double(origin[2]);
}

}  // namespace semanticmesh
