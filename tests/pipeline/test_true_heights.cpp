// `run --geoid`: heights above a geoid reach the 3D Tiles output as ellipsoidal heights.
// The same district is run twice, its heights taken as ellipsoidal and as EGM96: every
// tile's ECEF origin moves along its up by the geoid's undulation there, read from the
// grid by hand (tests/support/gtx_grid.hpp), and nothing else moves.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "gtx_grid.hpp"
#include "run_outputs.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::read_text;
using testing::run_semanticmesh;
using testing::TempDir;

// Each content's tile origin in ECEF (its composed transform's translation), by uri.
std::map<std::string, Vec3> tile_origins(const fs::path& tileset) {
  std::map<std::string, Vec3> out;
  for (const auto& [uri, c] : testing::tileset_contents(json::parse(read_text(tileset))))
    out[uri] = {c.to_ecef[12], c.to_ecef[13], c.to_ecef[14]};
  return out;
}

TEST(TrueHeights, AGeoidMovesEveryTileUpByItsUndulation) {
  REQUIRE_EGM96_GRID();
  TempDir dir;
  for (const char* geoid : {"", "egm96"}) {
    auto args = testing::district_run_args(testing::six_buildings().district,
                                           dir / (*geoid ? geoid : "ellipsoidal"));
    args.insert(args.end(), {"--formats", "3dtiles"});
    if (*geoid) args.insert(args.end(), {"--geoid", geoid});
    const auto r = run_semanticmesh(args);
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const auto plain = tile_origins(dir / "ellipsoidal/tileset.json");
  const auto egm96 = tile_origins(dir / "egm96/tileset.json");
  ASSERT_EQ(plain.size(), egm96.size());
  ASSERT_GE(plain.size(), 6u);
  const testing::GtxGrid grid(testing::kEgm96Grid);
  for (const auto& [uri, p] : plain) {
    SCOPED_TRACE(uri);
    ASSERT_TRUE(egm96.count(uri));
    const tiling::Geodetic g = tiling::ecef_to_geodetic(p);
    const double undulation = grid.at(g.lat, g.lon);
    EXPECT_LT(undulation, -1.0);  // about -4.4 m around (31.2 N, 117.1 E)
    const double lat = g.lat * M_PI / 180, lon = g.lon * M_PI / 180;
    const Vec3 up{std::cos(lat) * std::cos(lon), std::cos(lat) * std::sin(lon), std::sin(lat)};
    const Vec3& q = egm96.at(uri);
    double off = 0;
    for (int i = 0; i < 3; ++i)
      off += std::pow(q[i] - p[i] - undulation * up[i], 2);
    EXPECT_LT(std::sqrt(off), 0.01);
  }
  // The placements' positions (the viewer's) move with them.
  const json a = json::parse(read_text(dir / "ellipsoidal/report.json"));
  const json b = json::parse(read_text(dir / "egm96/report.json"));
  ASSERT_EQ(a["buildings"].size(), b["buildings"].size());
  const json& pa = a["buildings"][0]["components"][0]["position"];
  const json& pb = b["buildings"][0]["components"][0]["position"];
  EXPECT_NEAR(pb["height"].get<double>() - pa["height"].get<double>(),
              grid.at(pa["lat"].get<double>(), pa["lon"].get<double>()), 0.01);
  EXPECT_NEAR(pb["lat"].get<double>(), pa["lat"].get<double>(), 1e-9);
}

// A geoid whose grid PROJ does not have (EGM2008's is not in Debian's proj-data): the run
// does not start, rather than write heights tens of metres off.
TEST(TrueHeights, AGeoidWithoutItsGridStopsTheRunBeforeItStarts) {
  TempDir dir;
  auto args = testing::district_run_args(testing::six_buildings().district, dir / "out");
  args.insert(args.end(), {"--formats", "3dtiles", "--geoid", "egm2008"});
  const auto r = run_semanticmesh(args);
  if (r.exit_code == 0) GTEST_SKIP() << "this machine has the EGM2008 grid";
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("needs a geoid grid PROJ does not have"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out/tileset.json"));
}

TEST(TrueHeights, AGeoidForACrsThatSaysItsHeightsIsRefused) {
  TempDir dir;
  auto args = testing::district_run_args(testing::six_buildings().district, dir / "out");
  args.insert(args.end(), {"--geoid", "EPSG:4326"});
  const auto r = run_semanticmesh(args);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("--geoid EPSG:4326: EPSG:4326 is not a vertical CRS PROJ knows"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace semanticmesh
