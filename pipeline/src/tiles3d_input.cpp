#include "tiles3d_input.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>

#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/utm_zone.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;
using io::Tiles3dVolume;

const Crs kEcef{Crs::Kind::Epsg, 4978, 0, 0, 0, {}};

// Points of the volume, in ECEF, whose box in a projected frame holds the volume's: a
// box's or a sphere's bounding cube's corners; a region's corners and edge midpoints at
// both heights (its edges curve on the map).
std::vector<Vec3> volume_points(const Tiles3dVolume& v) {
  const auto& n = v.values;
  std::vector<Vec3> out;
  if (v.kind == Tiles3dVolume::Kind::Region) {
    constexpr double kDegrees = 180.0 / 3.141592653589793238462643383279502884;
    for (int i = 0; i <= 2; ++i)
      for (int j = 0; j <= 2; ++j)
        for (double h : {n[4], n[5]}) {
          const double lon = n[0] + (n[2] - n[0]) * i / 2.0;
          const double lat = n[1] + (n[3] - n[1]) * j / 2.0;
          out.push_back(tiling::geodetic_to_ecef({lat * kDegrees, lon * kDegrees, h}));
        }
    return out;
  }
  const Vec3 c{n[0], n[1], n[2]};
  std::array<Vec3, 3> axes{};
  if (v.kind == Tiles3dVolume::Kind::Box)
    axes = {Vec3{n[3], n[4], n[5]}, Vec3{n[6], n[7], n[8]}, Vec3{n[9], n[10], n[11]}};
  else
    axes = {Vec3{n[3], 0, 0}, Vec3{0, n[3], 0}, Vec3{0, 0, n[3]}};
  for (int corner = 0; corner < 8; ++corner) {
    Vec3 p = c;
    for (int a = 0; a < 3; ++a)
      p = (corner >> a & 1) ? add(p, axes[a]) : sub(p, axes[a]);
    out.push_back(io::apply_transform(v.transform, p));
  }
  return out;
}

Bounds box_of(const std::vector<Vec3>& points) {
  Bounds b;
  for (const Vec3& p : points) {
    for (int k = 0; k < 3; ++k) {
      b.min[k] = b.empty ? p[k] : std::min(b.min[k], p[k]);
      b.max[k] = b.empty ? p[k] : std::max(b.max[k], p[k]);
    }
    b.empty = false;
  }
  return b;
}

// --srs or the UTM zone of the root volume's centre; --origin or that centre in whole
// metres (z 0: heights stay ellipsoidal, as the projected CRS's).
Result<LocalFrame> working_frame(const Tiles3dVolume& root, const std::string& srs,
                                 const std::string& origin, const std::string& file) {
  const std::vector<Vec3> points = volume_points(root);
  Vec3 centre{0, 0, 0};
  for (const Vec3& p : points)
    centre = add(centre, scale(p, 1.0 / points.size()));
  LocalFrame frame;
  if (srs.empty()) {
    frame.crs = tiling::utm_zone_crs(tiling::ecef_to_geodetic(centre));
  } else {
    Result<Crs> crs = parse_crs(srs);
    if (!crs) return {std::nullopt, std::move(crs.diagnostics)};
    frame.crs = *crs;
  }
  if (!origin.empty()) {
    Result<Vec3> o = parse_origin(origin);
    if (!o) return {std::nullopt, std::move(o.diagnostics)};
    frame.origin = *o;
    return make_result(std::move(frame), {});
  }
  Result<tiling::CrsTransform> to_frame = tiling::CrsTransform::create(kEcef, frame.crs);
  if (!to_frame) return {std::nullopt, std::move(to_frame.diagnostics)};
  Result<Vec3> c = to_frame->apply(centre);
  if (!c) {
    return make_error<LocalFrame>(file, 0,
                                  "the tile set's centre cannot be brought into " +
                                      to_string(frame.crs) + ": give another --srs");
  }
  frame.origin = {std::round((*c)[0]), std::round((*c)[1]), 0.0};
  return make_result(std::move(frame), {});
}

// A tile's name: its content's path from the top tileset.json's folder ("0/1/2.glb"),
// unique (a content named twice gets "#2", "#3"), so tiles sort and name files as the
// folders of a ContextCapture set do.
std::vector<std::string> tile_names(const io::Tiles3dTree& tree) {
  const fs::path base = tree.tileset_json.parent_path();
  std::vector<std::string> names;
  std::map<std::string, int> seen;
  for (const io::Tiles3dContent& c : tree.contents) {
    std::string name = c.path.lexically_relative(base).generic_string();
    if (name.empty() || name.starts_with("..")) name = c.uri;
    if (const int n = ++seen[name]; n > 1) name.append(1, '#').append(std::to_string(n));
    names.push_back(std::move(name));
  }
  return names;
}

}  // namespace

Result<Tiles3dInput> open_tiles3d_input(const fs::path& tileset,
                                        const io::Tiles3dReadOptions& options,
                                        const std::string& srs, const std::string& origin) {
  Result<io::Tiles3dTree> tree = io::read_tiles3d_tree(tileset, options);
  if (!tree) return {std::nullopt, std::move(tree.diagnostics)};
  Diagnostics d = std::move(tree.diagnostics);
  const std::string file = tree->tileset_json.string();
  Result<LocalFrame> frame = working_frame(tree->root_volume, srs, origin, file);
  d.append(frame.diagnostics);
  if (!frame) return {std::nullopt, std::move(d)};
  Result<tiling::CrsTransform> to_frame = tiling::CrsTransform::create(kEcef, frame->crs);
  d.append(to_frame.diagnostics);
  if (!to_frame) return {std::nullopt, std::move(d)};

  const std::vector<std::string> names = tile_names(*tree);
  std::vector<size_t> order(names.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return names[a] < names[b]; });
  Tiles3dInput in;
  in.layout.frame = *frame;
  in.layout.dir = tree->tileset_json.parent_path();
  in.layout.format = io::TileFormat::Tiles3d;
  for (size_t k : order) {
    const io::Tiles3dContent& content = tree->contents[k];
    std::vector<Vec3> points = volume_points(content.volume);
    if (Diagnostics e = to_frame->apply_all(points); e.has_errors()) {
      d.error(file, 0,
              content.tile_path + ": its bounding volume cannot be brought into " +
                  to_string(frame->crs) + " (" + e.items().front().message +
                  "): give another --srs");
      return {std::nullopt, std::move(d)};
    }
    for (Vec3& p : points)
      p = sub(p, frame->origin);
    in.extents.push_back(box_of(points));
    in.layout.tiles.push_back({names[k], {content.path}, {}, {}});
    in.contents.push_back(content);
  }
  return make_result(std::move(in), std::move(d));
}

Result<MeshSoup> read_tiles3d_tile(const io::Tiles3dContent& content, const LocalFrame& frame) {
  Result<MeshSoup> soup = io::read_tiles3d_content(content);
  if (!soup) return soup;
  // One per call: a CrsTransform is not shared between threads, and tiles load in parallel.
  Result<tiling::CrsTransform> to_frame = tiling::CrsTransform::create(kEcef, frame.crs);
  soup.diagnostics.append(to_frame.diagnostics);
  if (!to_frame) return {std::nullopt, std::move(soup.diagnostics)};
  if (Diagnostics e = to_frame->apply_all(soup->positions); e.has_errors()) {
    soup.diagnostics.error(content.path.string(), 0,
                           "its vertices cannot be brought into " + to_string(frame.crs) + " (" +
                               e.items().front().message + ")");
    return {std::nullopt, std::move(soup.diagnostics)};
  }
  for (Vec3& p : soup->positions)
    p = sub(p, frame.origin);
  return soup;
}

}  // namespace semanticmesh::pipeline
