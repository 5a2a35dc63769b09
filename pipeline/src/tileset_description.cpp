#include "semanticmesh/pipeline/tileset_description.hpp"

#include <algorithm>
#include <set>

#include "tileset_input.hpp"

namespace semanticmesh::pipeline {
namespace {

void grow(Bounds& box, const Point2& lo, const Point2& hi) {
  for (int k = 0; k < 2; ++k) {
    box.min[k] = box.empty ? lo[k] : std::min(box.min[k], lo[k]);
    box.max[k] = box.empty ? hi[k] : std::max(box.max[k], hi[k]);
  }
  box.empty = false;
}

}  // namespace

Result<TilesetDescription> describe_tileset(const TilesetArgs& args,
                                            const std::function<void(size_t, size_t)>& progress) {
  Result<TilesetInput> input = open_tileset_input(args);
  if (!input) return {std::nullopt, std::move(input.diagnostics)};
  Diagnostics d = std::move(input.diagnostics);
  const TilesetInput& in = *input;
  TilesetDescription out;
  out.format = in.layout.format;
  out.frame = in.layout.frame;
  out.lod = in.layout.lod;
  std::set<int> levels;
  for (const io::TileFiles& t : in.layout.tiles)
    levels.insert(t.levels.begin(), t.levels.end());
  out.levels.assign(levels.begin(), levels.end());
  if (out.format == io::TileFormat::Tiles3d) {
    io::Tiles3dReadOptions options;
    if (args.geometric_error >= 0) options.geometric_error = args.geometric_error;
    // The tree again, whole: the input keeps only the chosen contents.
    if (Result<io::Tiles3dTree> tree = io::read_tiles3d_tree(args.tiles, options)) {
      out.version = tree->version;
      out.tree_tiles = tree->tiles;
      out.max_depth = tree->max_depth;
      out.geometric_errors = tree->geometric_errors;
    }
    out.geometric_error = options.geometric_error;
  }
  // Heights are not in a job's extents (2D); the tiles read give them.
  for (const tiling::TileExtent& e : in.extents)
    grow(out.extent, e.lo, e.hi);
  std::set<std::string> textures;
  double zmin = 0, zmax = 0;
  bool any_z = false;
  const size_t n = in.layout.tiles.size();
  for (size_t k = 0; k < n; ++k) {
    TileDescription tile{in.layout.tiles[k].name, 0, 0, in.unreadable[k]};
    if (tile.problem.empty()) {
      Result<MeshSoup> soup =
          in.single_mesh ? make_result(MeshSoup(*in.single_mesh), {}) : read_tile(in, k);
      d.append(soup.diagnostics);
      if (soup) {
        tile.faces = soup->face_count();
        tile.vertices = soup->vertex_count();
        for (const Material& m : soup->materials) {
          if (!m.texture_path.empty()) textures.insert(m.texture_path.string());
        }
        const Bounds b = bounds(*soup);
        if (!b.empty) {
          zmin = any_z ? std::min(zmin, b.min[2]) : b.min[2];
          zmax = any_z ? std::max(zmax, b.max[2]) : b.max[2];
          any_z = true;
        }
      } else {
        tile.problem = format(soup.diagnostics.items().back());
      }
    }
    out.faces += tile.faces;
    out.vertices += tile.vertices;
    out.tiles.push_back(std::move(tile));
    if (progress) progress(k + 1, n);
  }
  out.textures = textures.size();
  out.extent.min[2] = zmin;
  out.extent.max[2] = zmax;
  return make_result(std::move(out), std::move(d));
}

}  // namespace semanticmesh::pipeline
