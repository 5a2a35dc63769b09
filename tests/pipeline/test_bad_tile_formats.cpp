// A broken OSGB or 3D Tiles tile costs only the buildings on it, as a broken OBJ tile does
// (test_bad_tiles.cpp): the six-building district delivered by other software
// (tile_format_sets.hpp), one tile spoiled the way deliveries are - cut short, random
// bytes, a file lost.

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "run_outputs.hpp"
#include "test_support.hpp"
#include "tile_format_sets.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::read_text;
using testing::TempDir;
using testing::write_text;

// b0003 and b0006 stand on this tile and Tile_+000_+000; the other four on the latter only.
constexpr const char* kTile = "Tile_+001_+000";

struct BadTile {
  std::string name;
  bool osgb;  // else 3D Tiles (b3dm)
  // Spoils the copy of the tile set in `set` (the folder holding metadata.xml or
  // tileset.json).
  std::function<void(const fs::path& set)> spoil;
  std::string lost;    // report.json's tile_problems[0].lost
  std::string reason;  // part of its reason
};

void PrintTo(const BadTile& c, std::ostream* os) {
  *os << c.name;
}

void cut_in_half(const fs::path& file) {
  const std::string bytes = read_text(file);
  write_text(file, bytes.substr(0, bytes.size() / 2));
}

void random_bytes(const fs::path& file) {
  std::string bytes(4000, '\0');
  uint32_t x = 777;
  for (char& b : bytes)
    b = static_cast<char>((x = x * 1664525u + 1013904223u) >> 24);
  write_text(file, bytes);
}

fs::path osgb_file(const fs::path& set, const std::string& suffix) {
  return set / "Data" / kTile / (std::string(kTile) + suffix);
}

fs::path b3dm_file(const fs::path& set) {
  return set / (std::string(kTile) + ".b3dm");
}

const std::vector<BadTile>& cases() {
  static const std::vector<BadTile> c = {
      {"OsgbLeafCutShort", true,
       [](const fs::path& s) { cut_in_half(osgb_file(s, "_L17_1.osgb")); }, "everything",
       "_L17_1.osgb"},
      {"OsgbRootRandomBytes", true, [](const fs::path& s) { random_bytes(osgb_file(s, ".osgb")); },
       "everything", "not an OSGB file OpenSceneGraph can read"},
      {"OsgbChildLost", true, [](const fs::path& s) { fs::remove(osgb_file(s, "_L16_0.osgb")); },
       "everything", "no such file"},
      {"B3dmCutShort", false, [](const fs::path& s) { cut_in_half(b3dm_file(s)); }, "everything",
       "truncated"},
      {"B3dmRandomBytes", false, [](const fs::path& s) { random_bytes(b3dm_file(s)); },
       "everything", "neither b3dm nor binary glTF"},
      {"B3dmLost", false, [](const fs::path& s) { fs::remove(b3dm_file(s)); }, "everything",
       "not found: the content of"},
  };
  return c;
}

class BadTileFormats : public ::testing::TestWithParam<BadTile> {};

TEST_P(BadTileFormats, CostOnlyTheBuildingsOnTheTile) {
  const BadTile& c = GetParam();
  TempDir dir;
  const fs::path set = dir / "set";
  fs::copy(c.osgb ? testing::osgb_tiles() / "tiles" : testing::tiles3d_sets() / "b3dm", set,
           fs::copy_options::recursive);
  c.spoil(set);
  std::vector<std::string> args =
      testing::district_run_args(testing::reference().district, dir / "out");
  args[2] = (c.osgb ? set : set / "tileset.json").string();
  if (!c.osgb) args.insert(args.end(), {"--srs", "EPSG:32650", "--origin", "512000,3456000,0"});
  const testing::CommandResult r = testing::run_semanticmesh(args);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("run INCOMPLETE"), std::string::npos) << r.out;
  const std::string tile = c.osgb ? kTile : std::string(kTile) + ".b3dm";
  const json report = json::parse(read_text(dir / "out/report.json"));
  EXPECT_EQ(report["failed_tiles"], json::array({tile}));
  ASSERT_EQ(report["tile_problems"].size(), 1u);
  EXPECT_EQ(report["tile_problems"][0]["lost"], c.lost);
  EXPECT_NE(report["tile_problems"][0]["reason"].get<std::string>().find(c.reason),
            std::string::npos)
      << report["tile_problems"][0];
  const json intact = json::parse(read_text(testing::reference().out / "report.json"));
  EXPECT_EQ(report["totals"]["placements"], intact["totals"]["placements"]);  // all reported
  std::set<std::string> incomplete;
  for (const auto& b : report["buildings"])
    if (!b["complete"].get<bool>()) incomplete.insert(b["id"].get<std::string>());
  // The buildings on the tile. An OSGB tile's extent is its root's bounding sphere (no
  // tile is read to plan the job): buildings whose footprints meet that sphere's box
  // wait for the tile too, and are called incomplete with it although no face of theirs
  // was on it.
  const std::set<std::string> on_tile = {"b0003", "b0006"};
  const std::set<std::string> near_tile = {"b0002", "b0003", "b0005", "b0006"};
  EXPECT_EQ(incomplete, c.osgb ? near_tile : on_tile);
}

INSTANTIATE_TEST_SUITE_P(Kinds, BadTileFormats, ::testing::ValuesIn(cases()),
                         [](const auto& param_info) { return param_info.param.name; });

}  // namespace
}  // namespace semanticmesh
