#include "semanticmesh/io/tileset_json.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>

#include "json_file.hpp"
#include "semanticmesh/io/text_file.hpp"

namespace semanticmesh::io {
namespace {

using nlohmann::ordered_json;

template <size_t N>
bool all_finite(const std::array<double, N>& values) {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// Everything a viewer would choke on, for one tile; `where` names it for the message.
void check_tile(const TilesetNode& tile, const std::string& where, const std::string& file,
                Diagnostics& d) {
  auto problem = [&](const char* what) {
    std::string m = where;
    m += ": ";
    m += what;
    d.error(file, 0, std::move(m));
  };
  if (!std::isfinite(tile.geometric_error)) problem("geometric error is not finite");
  if (tile.geometric_error < 0) problem("geometric error is negative");
  if (tile.transform && !all_finite(*tile.transform)) problem("a transform number is not finite");
  const TileBoundingVolume& v = tile.bounding_volume;
  if (v.kind == TileBoundingVolume::Kind::Box) {
    if (!all_finite(v.box)) problem("a box number is not finite");
    return;
  }
  const std::array<double, 6>& r = v.region;
  if (!all_finite(r)) {
    problem("a region number is not finite");
    return;
  }
  // West above east is allowed: the region crosses the antimeridian.
  if (std::abs(r[0]) > std::numbers::pi || std::abs(r[2]) > std::numbers::pi)
    problem("region longitude outside [-pi, pi]");
  if (std::abs(r[1]) > std::numbers::pi / 2 || std::abs(r[3]) > std::numbers::pi / 2) {
    problem("region latitude outside [-pi/2, pi/2]");
  }
  if (r[1] > r[3]) problem("region south above north");
  if (r[4] > r[5]) problem("region minimum height above maximum");
}

template <size_t N>
ordered_json numbers(const std::array<double, N>& values) {
  ordered_json a = ordered_json::array();
  for (double v : values)
    a.push_back(v);
  return a;
}

ordered_json tile_json(const TilesetNode& tile, const std::string& where, const std::string& file,
                       Diagnostics& d) {
  check_tile(tile, where, file, d);
  ordered_json j;
  const TileBoundingVolume& v = tile.bounding_volume;
  if (v.kind == TileBoundingVolume::Kind::Box) {
    j["boundingVolume"] = {{"box", numbers(v.box)}};
  } else {
    j["boundingVolume"] = {{"region", numbers(v.region)}};
  }
  j["geometricError"] = tile.geometric_error;
  j["refine"] = tile.refine == TileRefine::Add ? "ADD" : "REPLACE";
  if (tile.transform) j["transform"] = numbers(*tile.transform);
  if (!tile.content_uri.empty()) j["content"] = {{"uri", tile.content_uri}};
  if (!tile.children.empty()) {
    ordered_json children = ordered_json::array();
    for (size_t i = 0; i < tile.children.size(); ++i) {
      std::string child = where;
      child += ".children[";
      child += std::to_string(i);
      child += "]";
      children.push_back(tile_json(tile.children[i], child, file, d));
    }
    j["children"] = std::move(children);
  }
  return j;
}

}  // namespace

Diagnostics write_tileset_json(const std::filesystem::path& path, const TilesetNode& root,
                               const TilesetJsonOptions& options) {
  Diagnostics d;
  const std::string file = path.string();
  ordered_json tileset;
  tileset["asset"] = {{"version", "1.1"}, {"generator", options.generator}};
  const double error = options.geometric_error.value_or(root.geometric_error);
  if (!std::isfinite(error) || error < 0) {
    d.error(file, 0, "the tileset's geometric error must be a finite number >= 0");
  }
  tileset["geometricError"] = error;
  tileset["root"] = tile_json(root, "root", file, d);
  if (d.has_errors()) return d;
  std::string text = detail::dump_json(tileset, options.indent);
  text += '\n';
  d.append(write_text_file(path, text));
  return d;
}

}  // namespace semanticmesh::io
