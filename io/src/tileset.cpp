// Tile set layouts. Folder listings only, through error codes (no filesystem exception
// may escape), each sorted: directory order differs between file systems and machines.

#include "semanticmesh/io/tileset.hpp"

#include <algorithm>
#include <charconv>
#include <set>
#include <string_view>
#include <system_error>

#include "semanticmesh/io/tileset_metadata.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTilePrefix = "Tile_";
constexpr const char* kLayoutHint =
    "a ContextCapture tile set folder holds metadata.xml and "
    "Data/Tile_<x>_<y>/ with OBJ or OSGB tiles";

// The entries of `dir` sorted by file name; `ec` set when it cannot be listed.
std::vector<fs::directory_entry> sorted_entries(const fs::path& dir, std::error_code& ec) {
  std::vector<fs::directory_entry> out;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    out.push_back(*it);
  std::sort(out.begin(), out.end(), [](const fs::directory_entry& a, const fs::directory_entry& b) {
    return a.path().filename().native() < b.path().filename().native();
  });
  return out;
}

std::string_view extension(TileFormat format) {
  return format == TileFormat::Osgb ? ".osgb" : ".obj";
}

// n when `file` is "<tile>_L<n>_<anything><ext>", else nullopt.
std::optional<int> lod_of(std::string_view file, std::string_view tile, std::string_view ext) {
  if (!file.starts_with(tile) || !file.ends_with(ext)) return std::nullopt;
  std::string_view rest = file.substr(tile.size(), file.size() - tile.size() - ext.size());
  if (!rest.starts_with("_L")) return std::nullopt;
  rest.remove_prefix(2);
  int n = -1;
  const auto [ptr, ec] = std::from_chars(rest.data(), rest.data() + rest.size(), n);
  if (ec != std::errc() || ptr == rest.data() + rest.size() || *ptr != '_' || n < 0)
    return std::nullopt;
  return n;
}

std::string list_levels(const std::set<int>& levels) {
  std::string s;
  for (int n : levels) {
    if (!s.empty()) s += ", ";
    s += std::to_string(n);
  }
  return s;
}

// The files of one tile folder in `format`, or empty with `problem` saying why the tile is
// skipped. OBJ: the root, or all of a level's files. OSGB: always the root, whose PagedLOD
// tree leads to every level; a requested level must have files in the folder.
std::vector<fs::path> tile_files(const fs::path& folder, const std::string& name, TileFormat format,
                                 const TileSetReadOptions& options, std::string& problem,
                                 std::set<int>& levels) {
  std::error_code ec;
  const std::vector<fs::directory_entry> entries = sorted_entries(folder, ec);
  if (ec) {
    problem = "cannot list this tile folder (" + ec.message() + "); the tile is skipped";
    return {};
  }
  const std::string ext(extension(format));
  const std::string kind = format == TileFormat::Osgb ? "OSGB" : "OBJ";
  std::vector<fs::path> root, chosen;
  for (const fs::directory_entry& e : entries) {
    if (!e.is_regular_file(ec)) continue;
    const std::string file = e.path().filename().string();
    if (file == name + ext) root.push_back(e.path());
    if (const std::optional<int> n = lod_of(file, name, ext)) {
      levels.insert(*n);
      if (options.lod == n) chosen.push_back(e.path());
    }
  }
  if (root.empty() && (!options.lod || format == TileFormat::Osgb)) {
    std::string m =
        "no root " + kind + " " + name + ext + " in this tile folder; the tile is skipped";
    if (format == TileFormat::Osgb)
      m += " (an OSGB tile's levels are reached from its root file)";
    else
      m += levels.empty() ? std::string(" (nor has it level-of-detail files)")
                          : " (it has levels of detail " + list_levels(levels) +
                                ": read one of those instead)";
    problem = std::move(m);
    return {};
  }
  if (!options.lod) return root;
  if (chosen.empty()) {
    const std::string lod = std::to_string(*options.lod);
    std::string m = "no files of level of detail " + lod + " (" + name + "_L" + lod;
    m += "_*" + ext + "); the tile is skipped";
    m += levels.empty() ? std::string(" (it has no level-of-detail files)")
                        : " (levels there: " + list_levels(levels) + ")";
    problem = std::move(m);
    return {};
  }
  return format == TileFormat::Osgb ? root : chosen;
}

// OBJ when any tile folder has OBJ tiles, else OSGB when any has OSGB ones (ContextCapture
// writes each format to its own production folder; OBJ was read first before OSGB was).
TileFormat detect_format(const std::vector<fs::directory_entry>& tile_folders) {
  bool osgb = false;
  std::error_code ec;
  for (const fs::directory_entry& folder : tile_folders) {
    const std::string name = folder.path().filename().string();
    for (fs::directory_iterator it(folder.path(), ec), end; !ec && it != end; it.increment(ec)) {
      const std::string file = it->path().filename().string();
      if (!file.starts_with(name)) continue;
      if (file.ends_with(".obj")) return TileFormat::Obj;
      osgb = osgb || file.ends_with(".osgb");
    }
  }
  return osgb ? TileFormat::Osgb : TileFormat::Obj;
}

}  // namespace

Result<TileSetLayout> read_tileset_layout(const fs::path& dir, const TileSetReadOptions& options) {
  const std::string where = dir.string();
  std::error_code ec;
  if (!fs::exists(dir, ec)) {
    return make_error<TileSetLayout>(
        where, 0, std::string("not found: expected a tile set folder (") + kLayoutHint + ")");
  }
  if (!fs::is_directory(dir, ec)) {
    return make_error<TileSetLayout>(
        where, 0,
        std::string("is not a folder: ") + kLayoutHint +
            "; to use one mesh file instead, give its frame with --srs and --origin");
  }
  if (options.lod && *options.lod < 0) {
    return make_error<TileSetLayout>(
        where, 0,
        "level of detail " + std::to_string(*options.lod) +
            " is invalid: levels are numbers >= 0 (the n of Tile_*_L<n>_*.obj)");
  }
  const fs::path metadata = dir / "metadata.xml";
  if (!fs::exists(metadata, ec)) {
    return make_error<TileSetLayout>(
        metadata.string(), 0,
        std::string("not found: ") + kLayoutHint +
            "; to use one mesh file instead, give its frame with --srs and --origin");
  }
  Result<LocalFrame> frame = read_tileset_metadata(metadata);
  Diagnostics diags = std::move(frame.diagnostics);

  TileSetLayout layout;
  layout.dir = dir;
  if (frame) layout.frame = *frame;
  const fs::path data = dir / "Data";
  if (!fs::is_directory(data, ec)) {
    diags.error(data.string(), 0,
                std::string(fs::exists(data, ec) ? "is not a folder: " : "not found: ") +
                    kLayoutHint + " (the tiles are in Data)");
    return make_result(std::move(layout), std::move(diags));
  }
  const std::vector<fs::directory_entry> entries = sorted_entries(data, ec);
  if (ec) {
    diags.error(data.string(), 0, "cannot list the tile folders: " + ec.message());
    return make_result(std::move(layout), std::move(diags));
  }
  std::vector<fs::directory_entry> folders;
  for (const fs::directory_entry& e : entries) {
    if (e.path().filename().string().starts_with(kTilePrefix) && e.is_directory(ec))
      folders.push_back(e);
  }
  layout.format = detect_format(folders);
  layout.lod = options.lod;
  size_t usable = 0;
  for (const fs::directory_entry& e : folders) {
    const std::string name = e.path().filename().string();
    std::string problem;
    std::set<int> levels;
    std::vector<fs::path> files =
        tile_files(e.path(), name, layout.format, options, problem, levels);
    usable += !files.empty();
    layout.tiles.push_back({name, std::move(files), std::move(problem),
                            std::vector<int>(levels.begin(), levels.end())});
  }
  if (folders.empty()) {
    diags.error(data.string(), 0,
                std::string("no Tile_* folder: ") + kLayoutHint + " (one folder per tile)");
  } else if (usable == 0) {
    for (const TileFiles& t : layout.tiles)  // why each is unusable, for the error below
      diags.warning((data / t.name).string(), 0, t.problem);
    std::string m = "none of the " + std::to_string(folders.size()) + " Tile_* folders has ";
    m += options.lod ? "files of level of detail " + std::to_string(*options.lod)
                     : "its root " + std::string(format_name(layout.format));
    m += " (see the warnings): no tile to read";
    diags.error(data.string(), 0, std::move(m));
  }
  return make_result(std::move(layout), std::move(diags));
}

TileSetLayout single_mesh_tileset(const fs::path& mesh, const LocalFrame& frame) {
  TileSetLayout layout;
  layout.frame = frame;
  layout.dir = mesh.parent_path();
  layout.format = TileFormat::Mesh;
  layout.tiles.push_back({mesh.stem().string(), {mesh}, {}, {}});
  return layout;
}

std::string_view format_name(TileFormat format) {
  switch (format) {
    case TileFormat::Obj:
      return "OBJ";
    case TileFormat::Osgb:
      return "OSGB";
    case TileFormat::Tiles3d:
      return "3D Tiles";
    case TileFormat::Mesh:
      return "mesh file";
  }
  return "?";
}

}  // namespace semanticmesh::io
