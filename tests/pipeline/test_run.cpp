// `semanticmesh run`, the district job, as an overnight user runs it: every placement
// reported once, the same bytes whatever the thread count, a bad tile isolated, and a
// SIGKILL at any moment followed by --resume giving the uninterrupted run's outputs.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "gltf_validator.hpp"
#include "run_outputs.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "test_support.hpp"

extern char** environ;

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::csv_without_timings;
using testing::expect_same_outputs;
using testing::expect_same_text;
using testing::read_text;
using testing::run_semanticmesh;
using testing::TempDir;
using testing::without_timings;

// One synthetic district and its uninterrupted two-thread run, which every other test
// compares with; made once per ctest run (run_outputs.hpp).
const fs::path& district() {
  return testing::six_buildings().district;
}
const fs::path& reference_run() {
  return testing::six_buildings().out;
}

std::vector<std::string> run_args(const fs::path& d, const fs::path& out) {
  return testing::district_run_args(d, out);
}

TEST(Run, TheReferenceRunCompletesAndSaysItsProgress) {
  const testing::SharedRun& r = testing::six_buildings();
  EXPECT_NE(r.printed.find("run complete"), std::string::npos) << r.printed;
  // Not a terminal: progress lines, the last one with everything done.
  EXPECT_NE(r.said.find("run: tiles 4/4, buildings 6/6"), std::string::npos) << r.said;
}

TEST(Run, ReportsEveryPlacementOnceWithAStatus) {
  const fs::path& out = reference_run();
  const json placements = json::parse(read_text(district() / "placements.geojson"));
  const json report = json::parse(read_text(out / "report.json"));
  std::multiset<std::string> ids;
  // A kind of failure, "none" exactly where fused, beside the reason.
  const auto add = [&](const json& c) {
    ids.insert(c["id"].get<std::string>());
    EXPECT_EQ(c["failure"] == "none", c["status"] == "fused") << c.dump();
  };
  for (const auto& b : report["buildings"]) {
    for (const auto& c : b["components"])
      add(c);
  }
  for (const auto& c : report["placements_without_building"])
    add(c);
  std::multiset<std::string> given;
  for (const auto& f : placements["features"])
    given.insert(f["properties"]["id"].get<std::string>());
  EXPECT_EQ(ids, given);
  const json& t = report["totals"];
  EXPECT_EQ(t["placements"].get<size_t>(), given.size());
  EXPECT_EQ(t["fused"].get<size_t>() + t["rejected"].get<size_t>() + t["failed"].get<size_t>(),
            given.size());
  EXPECT_EQ(t["rejected_as_expected"], t["expected_reject"]);
  EXPECT_GT(t["expected_reject"].get<int>(), 5);
  EXPECT_GE(t["fused_as_expected"].get<double>(), 0.98 * t["expected_fuse"].get<double>());
  EXPECT_EQ(t["buildings"], 6);
  EXPECT_EQ(t["incomplete_buildings"], 0);
  // One CSV line per placement, after the header.
  const std::string csv = read_text(out / "components.csv");
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')), given.size() + 1);
  EXPECT_TRUE(csv.starts_with("placement,building,component,status,reason,failure,group,"));
  for (const auto& b : report["buildings"])
    EXPECT_TRUE(fs::exists(out / b["file"].get<std::string>())) << b["id"];
  EXPECT_TRUE(report["seconds"].contains("components_per_second"));
}

TEST(Run, BuildingsCarryTheirGroupsAndMoveWithTheirTextures) {
  TempDir dir;
  fs::copy(reference_run(), dir / "moved", fs::copy_options::recursive);
  const json report = json::parse(read_text(dir / "moved/report.json"));
  for (const auto& b : report["buildings"]) {
    Result<MeshSoup> m = io::read_obj(dir / "moved" / b["file"].get<std::string>());
    ASSERT_TRUE(m.ok()) << b["id"];
    EXPECT_EQ(m.diagnostics.warning_count(), 0u) << b["id"];  // textures found where they moved
    ASSERT_TRUE(m->frame.has_value());
    std::set<std::string> groups;
    for (const SemanticGroup& g : m->groups)
      groups.insert(g.name);
    EXPECT_TRUE(groups.count("wall")) << b["id"];
    for (const auto& c : b["components"]) {
      if (c["status"] == "fused") {
        EXPECT_TRUE(groups.count(c["group"].get<std::string>())) << c["id"];
      }
    }
    for (const Material& mat : m->materials) {
      if (!mat.texture_path.empty()) {
        EXPECT_TRUE(fs::exists(mat.texture_path)) << mat.texture_path;
        EXPECT_EQ(fs::relative(mat.texture_path, dir / "moved").begin()->string(), "textures");
      }
    }
  }
}

TEST(Run, GlbAndTilesetAreValidAndGeoreferenced) {
  TempDir dir;
  auto args = run_args(district(), dir / "out");
  args.insert(args.end(), {"--formats", "glb,3dtiles"});
  const auto r = run_semanticmesh(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json tileset = json::parse(read_text(dir / "out/tileset.json"));
  EXPECT_EQ(tileset["asset"]["version"], "1.1");
  // Leaves: one content per building and per remainder tile; above them the levels of
  // detail. Each GLB valid.
  std::map<std::string, testing::TilesetContent> leaves, levels;
  for (auto& [uri, c] : testing::tileset_contents(tileset))
    (c.leaf ? leaves : levels)[uri] = c;
  const json report = json::parse(read_text(dir / "out/report.json"));
  EXPECT_EQ(leaves.size(), report["buildings"].size() + report["tiles"].size());
  EXPECT_GE(levels.size(), 1u);
  for (const auto& [uri, c] : levels)
    EXPECT_EQ(uri.rfind("lod/", 0), 0u) << uri;
  for (const auto& [uri, leaf] : leaves)
    EXPECT_TRUE(io::passes_gltf_validator(dir / "out" / uri)) << uri;
  for (const auto& [uri, level] : levels)
    EXPECT_TRUE(io::passes_gltf_validator(dir / "out" / uri)) << uri;
  EXPECT_FALSE(fs::exists(dir / "out/buildings/b0001.obj"));  // only what --formats asks
  // Georeferencing: each building tile's ECEF origin, back in the tile set's CRS, lies
  // within 1 m of its footprint's centroid.
  Result<FootprintSet> fps = io::read_footprints(district() / "footprints.gpkg");
  ASSERT_TRUE(fps.ok());
  Result<tiling::CrsTransform> to_crs =
      tiling::CrsTransform::create(*parse_crs("EPSG:4978"), *fps->crs);
  ASSERT_TRUE(to_crs.ok());
  for (const Footprint& f : fps->footprints) {
    const auto it = leaves.find("buildings/" + f.id + ".glb");
    ASSERT_NE(it, leaves.end()) << f.id;
    const std::array<double, 16>& m = it->second.to_ecef;
    Result<Vec3> p = to_crs->apply({m[12], m[13], m[14]});
    ASSERT_TRUE(p.ok());
    // The centroid, relative to the first vertex (UTM coordinates squared lose metres).
    double a = 0, cx = 0, cy = 0;
    const Ring& ring = f.polygons[0].outer;
    const Point2 o = ring[0];
    for (size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const double xj = ring[j][0] - o[0], yj = ring[j][1] - o[1];
      const double xi = ring[i][0] - o[0], yi = ring[i][1] - o[1];
      const double w = xj * yi - xi * yj;
      a += w;
      cx += (xj + xi) * w;
      cy += (yj + yi) * w;
    }
    EXPECT_LT(std::hypot((*p)[0] - o[0] - cx / (3 * a), (*p)[1] - o[1] - cy / (3 * a)), 1.0)
        << f.id;
  }
  // Every placement's position (for the viewer's "fly there"): WGS84 back in the CRS is
  // its centre, and `facing` is its normal turned into east-north-up (a UTM grid's axes
  // are within a few degrees of east and north here).
  Result<PlacementSet> placements = io::read_placements(district() / "placements.geojson");
  ASSERT_TRUE(placements.ok());
  std::map<std::string, const Placement*> by_id;
  for (const Placement& p : placements->placements)
    by_id[p.id] = &p;
  Result<tiling::CrsTransform> from_wgs84 =
      tiling::CrsTransform::create(*parse_crs("EPSG:4326"), *fps->crs);
  ASSERT_TRUE(from_wgs84.ok());
  size_t positions = 0;
  for (const json& b : report["buildings"]) {
    for (const json& c : b["components"]) {
      ASSERT_TRUE(c.contains("position")) << c["id"];
      const json& pos = c["position"];
      const Placement& p = *by_id.at(c["id"].get<std::string>());
      Result<Vec3> back = from_wgs84->apply(
          {pos["lon"].get<double>(), pos["lat"].get<double>(), pos["height"].get<double>()});
      ASSERT_TRUE(back.ok());
      EXPECT_LT(std::hypot((*back)[0] - p.centre[0], (*back)[1] - p.centre[1]), 0.01) << p.id;
      EXPECT_NEAR((*back)[2], p.centre[2], 1e-6) << p.id;
      const Vec3 f{pos["facing"][0].get<double>(), pos["facing"][1].get<double>(),
                   pos["facing"][2].get<double>()};
      EXPECT_NEAR(f[0] * f[0] + f[1] * f[1] + f[2] * f[2], 1.0, 1e-9) << p.id;
      const double cosine = f[0] * p.normal[0] + f[1] * p.normal[1] + f[2] * p.normal[2];
      EXPECT_GT(cosine, std::cos(3.0 * 3.14159265358979 / 180)) << p.id;
      ++positions;
    }
  }
  EXPECT_GT(positions, 50u);
}

TEST(Run, OneThreadAndTwoGiveTheSameBytes) {
  TempDir dir;
  auto args = run_args(district(), dir / "one");
  args.insert(args.end(), {"--threads", "1"});
  ASSERT_EQ(run_semanticmesh(args).exit_code, 0);
  expect_same_outputs(reference_run(), dir / "one");
}

// Starts the run, waits until its journal holds `lines` lines, kills it with SIGKILL.
void run_and_kill(const fs::path& out, size_t lines) {
  std::vector<std::string> args = run_args(district(), out);
  args.insert(args.end(), {"--threads", "2"});
  testing::run_and_kill(args, out / "journal.jsonl", lines);
}

TEST(Run, KilledAtAnyPointAndResumedGivesTheSameOutputs) {
  // Kill points through the run: after the header, amid tiles, amid buildings. (Between
  // journal lines the process may be anywhere: reading, fusing, halfway through a file.)
  for (size_t lines : {1u, 3u, 6u, 9u}) {
    TempDir dir;
    const fs::path out = dir / "killed";
    run_and_kill(out, lines);
    auto args = run_args(district(), out);
    args.push_back("--resume");
    const auto r = run_semanticmesh(args);
    ASSERT_EQ(r.exit_code, 0) << "killed after " << lines << " journal lines: " << r.err;
    expect_same_outputs(reference_run(), out);
    // A resume of a finished run redoes nothing and still says the same.
    ASSERT_EQ(run_semanticmesh(args).exit_code, 0);
    expect_same_outputs(reference_run(), out);
  }
}

TEST(Run, RefusesToMixRuns) {
  // A copy: the shared reference run is every other test's to read while this one runs.
  TempDir dir;
  const fs::path out = dir / "copy";
  fs::copy(reference_run(), out, fs::copy_options::recursive);
  // Again without --resume: the folder holds a run.
  const auto again = run_semanticmesh(run_args(district(), out));
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.err.find("--resume"), std::string::npos) << again.err;
  // --resume with other inputs.
  auto other = run_args(district(), out);
  other.insert(other.end(), {"--resume", "--tolerance", "0.4"});
  const auto r = run_semanticmesh(other);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.err.find("other inputs"), std::string::npos) << r.err;
}

// Inputs that cannot meet (issue 21, point 4): footprints 100 km from the tiles, which is
// what a wrong CRS looks like, and placements none of which lands on a footprint, are an
// error that names both extents - not a complete run of 0 buildings. Nothing is written.
TEST(Run, FootprintsAndTilesThatCannotMeetAreAnErrorNamingBothExtents) {
  TempDir dir;
  const fs::path far_footprints = dir / "far.geojson";
  {
    std::ofstream f(far_footprints);
    f << R"({"type": "FeatureCollection",
  "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32650"}},
  "features": [{"type": "Feature", "properties": {"id": "x"},
    "geometry": {"type": "Polygon", "coordinates":
      [[[412000, 3356000], [412020, 3356000], [412020, 3356020], [412000, 3356020], [412000, 3356000]]]}}]})";
  }
  auto args = run_args(district(), dir / "out");
  for (size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--footprints") args[i + 1] = far_footprints.string();
  }
  const auto r = run_semanticmesh(args);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no footprint meets any tile"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("the footprints span x 412000.0 .. 412020.0, y 3356000.0 .. 3356020.0"),
            std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the tiles x 5120"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("EPSG:32650"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "report.json"));

  // The district's placements moved 100 km west, without the building they name.
  json placements = json::parse(read_text(district() / "placements.geojson"));
  for (json& feature : placements["features"]) {
    feature["geometry"]["coordinates"][0] =
        feature["geometry"]["coordinates"][0].get<double>() - 1e5;
    feature["properties"].erase("building");
  }
  const fs::path far_placements = dir / "far_placements.geojson";
  std::ofstream(far_placements) << placements.dump();
  args = run_args(district(), dir / "out2");
  for (size_t i = 0; i + 1 < args.size(); ++i) {
    if (args[i] == "--placements") args[i + 1] = far_placements.string();
  }
  const auto p = run_semanticmesh(args);
  EXPECT_NE(p.exit_code, 0);
  EXPECT_NE(p.err.find("placements lands on a footprint: they span x 4120"), std::string::npos)
      << p.err;
  EXPECT_NE(p.err.find("the footprints x 5120"), std::string::npos) << p.err;
  EXPECT_FALSE(fs::exists(dir / "out2" / "report.json"));
}

// One --out is used by one run at a time (issue 21, point 5): while another process holds
// OUT/run.lock, a run there is refused with the holder's pid and touches nothing; once
// it is free (the holder ended, however), the run goes ahead and leaves no lock behind.
TEST(Run, ASecondRunOnTheSameOutIsRefusedWithTheHoldersPid) {
  TempDir dir;
  const fs::path out = dir / "out";
  fs::create_directories(out);
  auto holder = std::make_unique<testing::HeldLock>(out / "run.lock");
  ASSERT_TRUE(holder->held());
  const auto refused = run_semanticmesh(run_args(district(), out));
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(
      refused.err.find("another run is using this --out (pid " + std::to_string(::getpid()) + ")"),
      std::string::npos)
      << refused.err;
  EXPECT_FALSE(fs::exists(out / "journal.jsonl"));
  holder.reset();  // the holder ends
  const auto r = run_semanticmesh(run_args(district(), out));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "report.json"));
  EXPECT_FALSE(fs::exists(out / "run.lock"));
}

TEST(Run, AnUnreadableTileIsIsolated) {
  TempDir dir;
  fs::copy(district(), dir / "d", fs::copy_options::recursive);
  // Break a tile that holds a building spanning two tiles: a face with a vertex that does
  // not exist (its vertices still scan, so its extent is known).
  const json ref = json::parse(read_text(reference_run() / "report.json"));
  // Of the tiles under a building that spans several, the one fewest buildings stand on.
  std::map<std::string, size_t> on_tile;
  for (const auto& b : ref["buildings"]) {
    for (const auto& t : b["tiles"])
      ++on_tile[t.get<std::string>()];
  }
  std::string broken, spanning;
  for (const auto& b : ref["buildings"]) {
    if (b["tiles"].size() < 2) continue;
    for (const auto& t : b["tiles"]) {
      if (broken.empty() || on_tile[t.get<std::string>()] < on_tile[broken]) {
        broken = t.get<std::string>();
        spanning = b["id"].get<std::string>();
      }
    }
  }
  ASSERT_FALSE(broken.empty());
  const fs::path obj = dir / "d/tiles/Data" / broken / (broken + ".obj");
  testing::write_text(obj, read_text(obj) + "f 1 2 99999999\n");
  const auto r = run_semanticmesh(run_args(dir / "d", dir / "out"));
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_NE(r.out.find("INCOMPLETE"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(broken), std::string::npos) << r.err;  // the reader's error, named
  const json report = json::parse(read_text(dir / "out/report.json"));
  EXPECT_EQ(report["failed_tiles"], json::array({broken}));
  EXPECT_EQ(report["totals"]["placements"], ref["totals"]["placements"]);  // all reported
  size_t incomplete = 0, fused_elsewhere = 0;
  bool saw_spanning = false;
  for (const auto& b : report["buildings"]) {
    bool on_broken = false;
    for (const auto& t : b["tiles"])
      on_broken = on_broken || t == broken;
    EXPECT_FALSE(on_broken) << b["id"];  // nothing came from the broken tile
    if (b["id"] == spanning) {
      saw_spanning = true;
      EXPECT_FALSE(b["complete"].get<bool>());
      for (const auto& c : b["components"]) {
        EXPECT_EQ(c["status"], "failed");
        EXPECT_EQ(c["failure"], "incomplete_building") << c.dump();
      }
    }
    if (!b["complete"].get<bool>()) ++incomplete;
    for (const auto& c : b["components"])
      fused_elsewhere += c["status"] == "fused";
  }
  EXPECT_TRUE(saw_spanning) << spanning << " should be written, marked incomplete";
  EXPECT_EQ(report["totals"]["incomplete_buildings"].get<size_t>(), incomplete);
  EXPECT_GE(incomplete, 1u);
  EXPECT_GT(fused_elsewhere, 0u);  // the rest went on
  for (const auto& c : report["placements_without_building"]) {
    if (c["status"] == "failed") {
      EXPECT_EQ(c["failure"], "tile_unreadable") << c.dump();
      EXPECT_NE(c["reason"].get<std::string>().find(broken), std::string::npos) << c.dump();
    }
  }
}

}  // namespace
}  // namespace semanticmesh
