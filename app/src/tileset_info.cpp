#include "tileset_info.hpp"

#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "semanticmesh/app/cli.hpp"
#include "semanticmesh/core/text.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/pipeline/tileset_description.hpp"

namespace semanticmesh::app {
namespace {

using pipeline::TilesetDescription;

std::string join(const std::vector<int>& levels) {
  std::string s;
  for (int n : levels)
    s += (s.empty() ? "" : ", ") + std::to_string(n);
  return s;
}

nlohmann::ordered_json describe_json(const pipeline::TilesetArgs& args, const TilesetDescription& t,
                                     size_t warnings) {
  nlohmann::ordered_json j;
  j["tiles_path"] = args.tiles;
  j["format"] = io::format_name(t.format);
  j["frame"] = {{"srs", to_string(t.frame.crs)},
                {"origin", {t.frame.origin[0], t.frame.origin[1], t.frame.origin[2]}}};
  if (t.format == io::TileFormat::Tiles3d) {
    j["version"] = t.version;
    j["tree_tiles"] = t.tree_tiles;
    j["max_depth"] = t.max_depth;
    j["geometric_errors"] = t.geometric_errors;
    j["geometric_error"] = t.geometric_error ? nlohmann::json(*t.geometric_error) : nullptr;
  } else {
    j["levels"] = t.levels;
    j["lod"] = t.lod ? nlohmann::json(*t.lod) : nullptr;
  }
  j["extent"] = {{"min", {t.extent.min[0], t.extent.min[1], t.extent.min[2]}},
                 {"max", {t.extent.max[0], t.extent.max[1], t.extent.max[2]}}};
  j["faces"] = t.faces;
  j["vertices"] = t.vertices;
  j["textures"] = t.textures;
  size_t unreadable = 0;
  auto& tiles = j["tiles"] = nlohmann::json::array();
  for (const pipeline::TileDescription& tile : t.tiles) {
    nlohmann::ordered_json jt{
        {"name", tile.name}, {"faces", tile.faces}, {"vertices", tile.vertices}};
    if (!tile.problem.empty()) jt["problem"] = tile.problem;
    unreadable += !tile.problem.empty();
    tiles.push_back(std::move(jt));
  }
  j["unreadable_tiles"] = unreadable;
  j["warnings"] = warnings;
  return j;
}

void print_description(const pipeline::TilesetArgs& args, const TilesetDescription& t) {
  auto line = [](const char* key, const std::string& value) {
    std::printf("%-24s %s\n", key, value.c_str());
  };
  auto vec = [](const Vec3& v) {
    return format_double(v[0]) + " " + format_double(v[1]) + " " + format_double(v[2]);
  };
  size_t unreadable = 0;
  for (const pipeline::TileDescription& tile : t.tiles)
    unreadable += !tile.problem.empty();
  line("tile set", args.tiles);
  line("format", std::string(io::format_name(t.format)));
  line("frame", to_string(t.frame.crs) + " origin " + to_string(t.frame.origin));
  line("tiles", std::to_string(t.tiles.size()) +
                    (unreadable ? " (" + std::to_string(unreadable) + " unreadable)" : ""));
  if (t.format == io::TileFormat::Tiles3d) {
    line("version", t.version);
    line("tree", std::to_string(t.tree_tiles) + " tiles, depth " + std::to_string(t.max_depth));
    std::string errors;
    for (double e : t.geometric_errors)
      errors += (errors.empty() ? "" : ", ") + format_double(e);
    line("geometric errors", errors);
    line("read", t.geometric_error ? "at geometric error " + format_double(*t.geometric_error)
                                   : std::string("the finest tiles"));
  } else {
    line("levels of detail", t.levels.empty() ? std::string("(none)") : join(t.levels));
    line("read", t.lod ? "level " + std::to_string(*t.lod)
                       : std::string(t.format == io::TileFormat::Osgb ? "the finest level"
                                                                      : "the root OBJs"));
  }
  line("extent min", vec(t.extent.min));
  line("extent max", vec(t.extent.max));
  line("faces", std::to_string(t.faces));
  line("vertices", std::to_string(t.vertices));
  line("textures", std::to_string(t.textures));
  for (const pipeline::TileDescription& tile : t.tiles) {
    std::printf("  %-30s %zu faces%s%s\n", tile.name.c_str(), tile.faces,
                tile.problem.empty() ? "" : ": ", tile.problem.c_str());
  }
}

}  // namespace

int run_tileset_info(const pipeline::TilesetArgs& args, bool json) {
  const bool live = isatty(STDERR_FILENO);
  auto progress = [live](size_t done, size_t total) {
    if (live) std::fprintf(stderr, "\rreading tile %zu of %zu", done, total);
    if (live && done == total) std::fprintf(stderr, "\r\033[K");
  };
  Result<TilesetDescription> d = pipeline::describe_tileset(args, progress);
  print_diagnostics(d.diagnostics);
  if (!d) return kExitInputError;
  if (json)
    std::cout << describe_json(args, *d, d.diagnostics.warning_count()).dump(2) << '\n';
  else
    print_description(args, *d);
  size_t unreadable = 0;
  for (const pipeline::TileDescription& tile : d->tiles)
    unreadable += !tile.problem.empty();
  return unreadable == 0 ? kExitOk : kExitInputError;
}

}  // namespace semanticmesh::app
