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
    "Data/Tile_<x>_<y>/";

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

// n when `file` is "<tile>_L<n>_<anything>.obj", else nullopt.
std::optional<int> lod_of(std::string_view file, std::string_view tile) {
  constexpr std::string_view ext = ".obj";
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

// The OBJs of one tile folder, or empty with `problem` saying why the tile is skipped.
std::vector<fs::path> tile_objs(const fs::path& folder, const std::string& name,
                                const TileSetReadOptions& options, std::string& problem) {
  std::error_code ec;
  const std::vector<fs::directory_entry> entries = sorted_entries(folder, ec);
  if (ec) {
    problem = "cannot list this tile folder (" + ec.message() + "); the tile is skipped";
    return {};
  }
  std::vector<fs::path> root, chosen;
  std::set<int> levels;
  for (const fs::directory_entry& e : entries) {
    if (!e.is_regular_file(ec)) continue;
    const std::string file = e.path().filename().string();
    if (file == name + ".obj") root.push_back(e.path());
    if (const std::optional<int> n = lod_of(file, name)) {
      levels.insert(*n);
      if (options.lod == n) chosen.push_back(e.path());
    }
  }
  if (!options.lod) {
    if (root.empty()) {
      std::string m = "no root OBJ " + name + ".obj in this tile folder; the tile is skipped";
      m += levels.empty() ? std::string(" (nor has it level-of-detail files)")
                          : " (it has levels of detail " + list_levels(levels) +
                                ": read one of those instead)";
      problem = std::move(m);
    }
    return root;
  }
  if (chosen.empty()) {
    const std::string lod = std::to_string(*options.lod);
    std::string m = "no files of level of detail " + lod + " (" + name + "_L" + lod;
    m += "_*.obj); the tile is skipped";
    m += levels.empty() ? std::string(" (it has no level-of-detail files)")
                        : " (levels there: " + list_levels(levels) + ")";
    problem = std::move(m);
  }
  return chosen;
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
  size_t folders = 0, usable = 0;
  for (const fs::directory_entry& e : entries) {
    const std::string name = e.path().filename().string();
    if (!name.starts_with(kTilePrefix) || !e.is_directory(ec)) continue;
    ++folders;
    std::string problem;
    std::vector<fs::path> objs = tile_objs(e.path(), name, options, problem);
    usable += !objs.empty();
    layout.tiles.push_back({name, std::move(objs), std::move(problem)});
  }
  if (folders == 0) {
    diags.error(data.string(), 0,
                std::string("no Tile_* folder: ") + kLayoutHint + " (one folder per tile)");
  } else if (usable == 0) {
    for (const TileFiles& t : layout.tiles)  // why each is unusable, for the error below
      diags.warning((data / t.name).string(), 0, t.problem);
    std::string m = "none of the " + std::to_string(folders) + " Tile_* folders has ";
    m += options.lod ? "files of level of detail " + std::to_string(*options.lod)
                     : std::string("its root OBJ");
    m += " (see the warnings): no tile to read";
    diags.error(data.string(), 0, std::move(m));
  }
  return make_result(std::move(layout), std::move(diags));
}

TileSetLayout single_mesh_tileset(const fs::path& mesh, const LocalFrame& frame) {
  TileSetLayout layout;
  layout.frame = frame;
  layout.dir = mesh.parent_path();
  layout.tiles.push_back({mesh.stem().string(), {mesh}, {}});
  return layout;
}

}  // namespace semanticmesh::io
