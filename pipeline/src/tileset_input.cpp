#include "tileset_input.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/osgb.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/tile_grid.hpp"
#include "semanticmesh/tiling/vertical_datum.hpp"
#include "tiles3d_input.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;

Result<io::TileSetLayout> open_folder_layout(const TilesetArgs& a) {
  io::TileSetReadOptions options;
  if (a.lod >= 0) options.lod = a.lod;
  std::error_code ec;
  if (!fs::is_directory(a.tiles, ec)) return io::read_tileset_layout(a.tiles, options);  // says why
  if (!a.srs.empty() || !a.origin.empty()) {
    return make_error<io::TileSetLayout>(a.tiles, 0,
                                         "--srs and --origin are for a single mesh file or 3D "
                                         "Tiles; a tile set folder has them in metadata.xml");
  }
  if (a.geometric_error >= 0) {
    return make_error<io::TileSetLayout>(a.tiles, 0,
                                         "--geometric-error is for 3D Tiles; a ContextCapture "
                                         "tile set's levels are chosen with --lod");
  }
  return io::read_tileset_layout(a.tiles, options);
}

Result<io::TileSetLayout> open_mesh_layout(const TilesetArgs& a) {
  LocalFrame frame;
  if (a.srs.empty()) {
    return make_error<io::TileSetLayout>(
        a.tiles, 0, "a single mesh needs --srs (EPSG:n, ENU:lat,lon or WKT) and usually --origin");
  }
  if (a.geometric_error >= 0) {
    return make_error<io::TileSetLayout>(a.tiles, 0,
                                         "--geometric-error is for 3D Tiles, not a mesh file");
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

Result<TilesetInput> open_tiles3d(const TilesetArgs& a) {
  if (a.lod >= 0) {
    return make_error<TilesetInput>(a.tiles, 0,
                                    "--lod is for ContextCapture tile sets; a 3D Tiles set's "
                                    "levels are chosen with --geometric-error");
  }
  io::Tiles3dReadOptions options;
  if (a.geometric_error >= 0) options.geometric_error = a.geometric_error;
  Result<Tiles3dInput> t = open_tiles3d_input(a.tiles, options, a.srs, a.origin);
  if (!t) return {std::nullopt, std::move(t.diagnostics)};
  TilesetInput in;
  in.layout = std::move(t->layout);
  in.contents = std::move(t->contents);
  const size_t n = in.layout.tiles.size();
  in.unreadable.assign(n, {});
  std::error_code ec;
  for (size_t k = 0; k < n; ++k) {
    const Bounds& b = t->extents[k];
    in.extents.push_back({in.layout.tiles[k].name, {b.min[0], b.min[1]}, {b.max[0], b.max[1]}});
    const io::Tiles3dContent& c = in.contents[k];
    if (!fs::is_regular_file(c.path, ec)) {  // its bounding volume still says whose it was
      in.tile_errors.error(
          c.path.string(), 0,
          "not found: the content of " + c.tile_path + " ('" + c.uri + "'); the tile is skipped");
      in.unreadable[k] = format(in.tile_errors.items().back());
    }
  }
  return make_result(std::move(in), std::move(t.diagnostics));
}

// The box of a tile before it is read, or empty with the reason in `errors`.
Bounds scan_tile(const io::TileSetLayout& layout, const io::TileFiles& tile, Diagnostics& warnings,
                 Diagnostics& errors) {
  Bounds box;
  if (layout.format == io::TileFormat::Osgb) {
    Result<io::OsgbTileSummary> s = io::scan_osgb_tile(tile.files.front());
    (s ? warnings : errors).append(s.diagnostics);
    if (s && s->bounds.empty)
      errors.error(tile.files.front().string(), 0, "its root holds no geometry: nothing to read");
    return s ? s->bounds : box;
  }
  for (const fs::path& obj : tile.files) {
    Result<Bounds> b = io::scan_obj_bounds(obj);
    if (!b) {  // its errors say why
      errors.append(b.diagnostics);
      return Bounds{};
    }
    warnings.append(b.diagnostics);
    for (int i = 0; i < 3; ++i) {
      box.min[i] = box.empty ? b->min[i] : std::min(box.min[i], b->min[i]);
      box.max[i] = box.empty ? b->max[i] : std::max(box.max[i], b->max[i]);
    }
    box.empty = false;
  }
  return box;
}

// The tile set's frame with --geoid's datum for its heights.
Diagnostics apply_geoid(const TilesetArgs& args, io::TileSetLayout& layout) {
  if (args.geoid.empty()) return {};
  const auto refused = [&](const Diagnostics& why) {
    Diagnostics d;
    for (const Diagnostic& e : why)
      d.error(args.tiles, 0, "--geoid " + args.geoid + ": " + e.message);
    return d;
  };
  Result<Crs> crs = tiling::with_geoid(layout.frame.crs, args.geoid);
  if (!crs) return refused(crs.diagnostics);
  if (layout.format == io::TileFormat::Tiles3d) {  // its ECEF vertices come into that CRS
    Crs ecef;
    ecef.epsg = 4978;
    Result<tiling::CrsTransform> to_frame = tiling::CrsTransform::create(ecef, *crs);
    if (!to_frame) return refused(to_frame.diagnostics);
  }
  layout.frame.crs = *crs;
  return {};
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

TilesetKind tileset_kind(const fs::path& tiles) {
  std::error_code ec;
  if (tiles.extension() == ".json") return TilesetKind::Tiles3d;
  // A missing file named like a mesh is a mesh: its reader says it is missing.
  if (fs::is_regular_file(tiles, ec) ||
      (!fs::exists(tiles, ec) && io::format_of(tiles) != io::MeshFormat::Unknown))
    return TilesetKind::Mesh;
  if (fs::is_directory(tiles, ec) && !fs::exists(tiles / "metadata.xml", ec) &&
      fs::exists(tiles / "tileset.json", ec))
    return TilesetKind::Tiles3d;
  return TilesetKind::ContextCapture;
}

Result<MeshSoup> read_tile(const TilesetInput& input, size_t k) {
  const io::TileFiles& tile = input.layout.tiles[k];
  if (input.layout.format == io::TileFormat::Tiles3d)
    return read_tiles3d_tile(input.contents[k], input.layout.frame);
  if (input.layout.format == io::TileFormat::Osgb)
    return io::read_osgb_tile(tile.files.front(), {.lod = input.layout.lod});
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

namespace {

// The input as the files and the arguments but --geoid say.
Result<TilesetInput> open_any_kind(const TilesetArgs& args) {
  const TilesetKind kind = tileset_kind(args.tiles);
  if (kind == TilesetKind::Tiles3d) return open_tiles3d(args);
  const bool single = kind == TilesetKind::Mesh;
  Result<io::TileSetLayout> layout = single ? open_mesh_layout(args) : open_folder_layout(args);
  if (!layout) return {std::nullopt, std::move(layout.diagnostics)};
  TilesetInput in;
  in.layout = std::move(*layout);
  Diagnostics d = std::move(layout.diagnostics);
  const size_t n = in.layout.tiles.size();
  in.unreadable.assign(n, {});
  std::vector<char> scanned(n, 0);
  for (size_t k = 0; k < n; ++k) {
    const io::TileFiles& tile = in.layout.tiles[k];
    Bounds box;
    if (single) {  // read once, here: a PLY has no cheap vertex scan
      Result<MeshSoup> m = read_tile(in, k);
      d.append(m.diagnostics);
      if (!m) return {std::nullopt, std::move(d)};
      box = bounds(*m);
      in.single_mesh = std::move(*m);
    } else if (!tile.problem.empty()) {
      in.tile_errors.error((in.layout.dir / "Data" / tile.name).string(), 0, tile.problem);
    } else {
      box = scan_tile(in.layout, tile, d, in.tile_errors);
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

}  // namespace

Result<TilesetInput> open_tileset_input(const TilesetArgs& args) {
  Result<TilesetInput> in = open_any_kind(args);
  if (!in) return in;
  Diagnostics geoid = apply_geoid(args, in->layout);
  if (geoid.has_errors()) return {std::nullopt, std::move(geoid)};
  return in;
}

}  // namespace semanticmesh::pipeline
