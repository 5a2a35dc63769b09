#include "tileset_input.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/tiling/tile_grid.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;

Result<io::TileSetLayout> open_layout(const TilesetArgs& a) {
  if (!fs::is_regular_file(a.tiles)) {
    io::TileSetReadOptions options;
    if (a.lod >= 0) options.lod = a.lod;
    if (!a.srs.empty() || !a.origin.empty()) {
      return make_error<io::TileSetLayout>(a.tiles, 0,
                                           "--srs and --origin are for a single mesh file; a tile "
                                           "set folder has them in metadata.xml");
    }
    return io::read_tileset_layout(a.tiles, options);
  }
  LocalFrame frame;
  if (a.srs.empty()) {
    return make_error<io::TileSetLayout>(
        a.tiles, 0, "a single mesh needs --srs (EPSG:n, ENU:lat,lon or WKT) and usually --origin");
  }
  Result<Crs> crs = parse_crs(a.srs);
  if (!crs) return {std::nullopt, std::move(crs.diagnostics)};
  frame.crs = *crs;
  if (!a.origin.empty()) {
    Result<Vec3> o = parse_origin(a.origin);
    if (!o) return {std::nullopt, std::move(o.diagnostics)};
    frame.origin = *o;
  }
  return make_result(io::single_mesh_tileset(a.tiles, frame), {});
}

}  // namespace

std::string file_stem(const std::string& id) {
  std::string s = id;
  for (char& c : s) {
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '-' && c != '_' && c != '.' &&
        c != '+')
      c = '_';
  }
  return s.empty() || s[0] == '.' ? "_" + s : s;
}

Result<MeshSoup> read_tile(const io::TileFiles& tile) {
  MeshSoup soup;
  Diagnostics d;
  for (const fs::path& path : tile.files) {
    io::ObjReadOptions options;
    options.read_cut_short = true;  // what a cut-short tile holds is still its buildings'
    Result<MeshSoup> part = io::read_mesh(path, options);
    d.append(part.diagnostics);
    if (!part) return {std::nullopt, std::move(d)};
    append_soup(soup, *part);
  }
  return make_result(std::move(soup), std::move(d));
}

Result<TilesetInput> open_tileset_input(const TilesetArgs& args) {
  Result<io::TileSetLayout> layout = open_layout(args);
  if (!layout) return {std::nullopt, std::move(layout.diagnostics)};
  TilesetInput in;
  in.layout = std::move(*layout);
  Diagnostics d = std::move(layout.diagnostics);
  const size_t n = in.layout.tiles.size();
  in.unreadable.assign(n, {});
  std::vector<char> scanned(n, 0);
  const bool single = fs::is_regular_file(args.tiles);
  for (size_t k = 0; k < n; ++k) {
    const io::TileFiles& tile = in.layout.tiles[k];
    Bounds box;
    if (single) {  // read once, here: a PLY has no cheap vertex scan
      Result<MeshSoup> m = read_tile(tile);
      d.append(m.diagnostics);
      if (!m) return {std::nullopt, std::move(d)};
      box = bounds(*m);
      in.single_mesh = std::move(*m);
    } else if (!tile.problem.empty()) {
      in.tile_errors.error((in.layout.dir / "Data" / tile.name).string(), 0, tile.problem);
    } else {
      for (const fs::path& obj : tile.files) {
        Result<Bounds> b = io::scan_obj_bounds(obj);
        if (!b) {  // its errors say why
          in.tile_errors.append(b.diagnostics);
          box.empty = true;
          break;
        }
        d.append(b.diagnostics);
        for (int i = 0; i < 3; ++i) {
          box.min[i] = box.empty ? b->min[i] : std::min(box.min[i], b->min[i]);
          box.max[i] = box.empty ? b->max[i] : std::max(box.max[i], b->max[i]);
        }
        box.empty = false;
      }
    }
    if (!box.empty)
      scanned[k] = 1;
    else  // the error just added
      in.unreadable[k] = format(in.tile_errors.items().back());
    in.extents.push_back({tile.name, {box.min[0], box.min[1]}, {box.max[0], box.max[1]}});
  }
  in.extents = tiling::estimate_unknown_extents(std::move(in.extents), scanned);
  return make_result(std::move(in), std::move(d));
}

}  // namespace semanticmesh::pipeline
