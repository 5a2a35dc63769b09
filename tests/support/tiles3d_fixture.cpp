// Test support for the 3D Tiles reader's fixtures (tests/support/make_3dtiles_tileset.sh):
// re-expresses a ContextCapture OBJ tile set in one east-north-up frame, so that the
// third-party tools that turn OBJ into glTF see what 3D Tiles content holds, and the
// tests can compare exactly (UTM -> ECEF is not affine: ~0.5 mm over 100 m).
//
//   tiles3d_fixture CONTEXTCAPTURE_DIR OUT_DIR
//
// writes OUT_DIR/<tile>.obj (+ .mtl naming the original textures) per tile, positions in
// glTF's y-up axes (x = east, y = up, z = -north) of the ENU frame at the tile set's
// centre, and OUT_DIR/enu.json: {"transform": [16 numbers, ENU -> ECEF, column-major],
// "longitude_latitude_height": [the frame's origin, degrees and metres],
// "tiles": [{"name", "box": [12 numbers, the tile's 3D Tiles box in ENU z-up]}]}.

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/tiling/enu_anchor.hpp"

namespace sm = semanticmesh;

namespace {

int fail(const sm::Diagnostics& d) {
  for (const sm::Diagnostic& x : d)
    std::fprintf(stderr, "%s\n", sm::format(x).c_str());
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: tiles3d_fixture CONTEXTCAPTURE_DIR OUT_DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  const fs::path out = argv[2];
  auto layout = sm::io::read_tileset_layout(argv[1]);
  if (!layout) return fail(layout.diagnostics);
  std::vector<std::pair<std::string, sm::MeshSoup>> tiles;
  sm::Bounds all;
  for (const sm::io::TileFiles& t : layout->tiles) {
    if (t.files.empty()) continue;
    auto soup = sm::io::read_obj(t.files.front());
    if (!soup) return fail(soup.diagnostics);
    const sm::Bounds b = sm::bounds(*soup);
    for (int k = 0; k < 3; ++k) {
      all.min[k] = all.empty ? b.min[k] : std::min(all.min[k], b.min[k]);
      all.max[k] = all.empty ? b.max[k] : std::max(all.max[k], b.max[k]);
    }
    all.empty = false;
    tiles.emplace_back(t.name, std::move(*soup));
  }
  auto globe = sm::tiling::FrameToGlobe::create(layout->frame);
  if (!globe) return fail(globe.diagnostics);
  const sm::Vec3 centre{(all.min[0] + all.max[0]) / 2, (all.min[1] + all.max[1]) / 2, all.min[2]};
  auto anchor = sm::tiling::enu_anchor(*globe, centre);
  if (!anchor) return fail(anchor.diagnostics);
  const std::array<double, 16>& m = anchor->transform;
  const sm::tiling::Geodetic& g = anchor->geodetic;
  nlohmann::json index = {{"transform", m},
                          {"longitude_latitude_height", {g.lon, g.lat, g.height}},
                          {"tiles", nlohmann::json::array()}};
  fs::create_directories(out);
  for (auto& [name, soup] : tiles) {
    sm::Bounds b;
    for (sm::Vec3& p : soup.positions) {
      auto e = globe->to_ecef(p);
      if (!e) return fail(e.diagnostics);
      const sm::Vec3 d{(*e)[0] - m[12], (*e)[1] - m[13], (*e)[2] - m[14]};
      // ENU = the transform's rotation transposed times (ECEF - its origin).
      const sm::Vec3 enu{m[0] * d[0] + m[1] * d[1] + m[2] * d[2],
                         m[4] * d[0] + m[5] * d[1] + m[6] * d[2],
                         m[8] * d[0] + m[9] * d[1] + m[10] * d[2]};
      for (int k = 0; k < 3; ++k) {
        b.min[k] = b.empty ? enu[k] : std::min(b.min[k], enu[k]);
        b.max[k] = b.empty ? enu[k] : std::max(b.max[k], enu[k]);
      }
      b.empty = false;
      p = {enu[0], enu[2], -enu[1]};  // glTF's y-up axes
    }
    soup.frame.reset();
    if (auto d = sm::io::write_obj(soup, out / (name + ".obj")); d.has_errors()) return fail(d);
    std::array<double, 12> box{};
    for (int k = 0; k < 3; ++k) {
      box[k] = (b.min[k] + b.max[k]) / 2;
      box[3 + 4 * k] = std::max((b.max[k] - b.min[k]) / 2, 0.01);
    }
    index["tiles"].push_back({{"name", name}, {"box", box}});
  }
  std::ofstream(out / "enu.json") << std::setprecision(17) << index.dump(1);
  return 0;
}
