// Every kind of tile that cannot be read costs only the buildings on it: through `run`,
// through `--shard` + `merge`, and through `--mpi` (label mpi). One test per kind, each on
// the same district: 9 buildings on 16 tiles of 40 m, one tile spoiled the way real
// deliveries are (random bytes, cut short, no permission, a lost .mtl or texture...).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <set>

#include "run_outputs.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::read_text;
using testing::run_semanticmesh;
using testing::TempDir;
using testing::without_timings;
using testing::write_text;

// The tile spoiled in every case: building b0006 stands on it alone, b0003 and b0005 span
// it and other tiles (checked against the intact run below).
constexpr const char* kTile = "Tile_+002_+001";

// The district, with every third placement (the runs stay short; all kinds are kept).
const fs::path& district() {
  return testing::shared_output("nine_buildings_third_placements", [](const fs::path& p) {
    fs::copy(testing::nine_buildings(), p, fs::copy_options::recursive);
    json placements = json::parse(read_text(p / "placements.geojson"));
    json kept = json::array();
    for (size_t i = 0; i < placements["features"].size(); i += 3)
      kept.push_back(placements["features"][i]);
    placements["features"] = kept;
    write_text(p / "placements.geojson", placements.dump());
    return true;
  });
}

std::vector<std::string> run_args(const fs::path& d, const fs::path& out,
                                  const std::vector<std::string>& more = {}) {
  return testing::district_run_args(d, out, more);
}

const json& intact_report() {
  static const json report = [] {
    const fs::path& dir =
        testing::shared_output("nine_buildings_third_placements_run", [](const fs::path& d) {
          const auto r = run_semanticmesh(run_args(district(), d / "out"));
          EXPECT_EQ(r.exit_code, 0) << r.err;
          return r.exit_code == 0;
        });
    return json::parse(read_text(dir / "out/report.json"));
  }();
  return report;
}

const json* building(const json& report, const std::string& id) {
  for (const auto& b : report["buildings"]) {
    if (b["id"] == id) return &b;
  }
  return nullptr;
}

bool on_tile(const json& b) {
  for (const auto& t : b["tiles"]) {
    if (t == kTile) return true;
  }
  return false;
}

struct BadTile {
  std::string name;
  // Spoils the tile in `folder` (Data/<kTile>); `obj` is its OBJ.
  std::function<void(const fs::path& folder, const fs::path& obj)> spoil;
  std::string lost;         // report.json's tile_problems[0].lost
  std::string reason;       // part of its reason
  bool other_user = false;  // run as nobody (a file root may always read)
};

void PrintTo(const BadTile& c, std::ostream* os) {
  *os << c.name;
}

std::string cut(const fs::path& obj, size_t keep) {
  return read_text(obj).substr(0, keep);
}

const std::vector<BadTile>& cases() {
  static const std::vector<BadTile> c = {
      {"RandomBytes",
       [](const fs::path&, const fs::path& obj) {
         std::string bytes(3000, '\0');
         uint32_t x = 12345;
         for (char& b : bytes) {
           x = x * 1664525u + 1013904223u;
           b = static_cast<char>(x >> 24);
           if (b == '\n' || b == 'v') b = '#';  // no line that looks like a vertex
         }
         write_text(obj, bytes);
       },
       "everything", "has no vertices"},
      {"EmptyFile", [](const fs::path&, const fs::path& obj) { write_text(obj, ""); }, "everything",
       "the file is empty"},
      {"NoVertices",
       [](const fs::path&, const fs::path& obj) { write_text(obj, "# faces only\nf 1 2 3\n"); },
       "everything", "has no vertices"},
      {"ABadVertexSoTheExtentCannotBeScanned",
       [](const fs::path&, const fs::path& obj) {
         write_text(obj, "v 1 nan 3\n" + read_text(obj));
       },
       "everything", ":1: error: vertex 1 has a non-finite coordinate"},
      {"CutInTheMiddleOfALine",
       [](const fs::path&, const fs::path& obj) {
         const std::string text = read_text(obj);
         size_t at = text.find("\nf ", text.size() / 2);  // in the faces, mid-line
         write_text(obj, text.substr(0, at + 6));
       },
       "geometry", "cut short"},
      {"NoReadPermission",
       [](const fs::path&, const fs::path& obj) { fs::permissions(obj, fs::perms::none); },
       "everything", "Permission denied", true},
      {"MissingMtl",
       [](const fs::path& folder, const fs::path&) {
         fs::remove(folder / (std::string(kTile) + ".mtl"));
       },
       "appearance", "material library"},
      {"BrokenMtl",
       [](const fs::path& folder, const fs::path&) {
         write_text(folder / (std::string(kTile) + ".mtl"), "\x01\x02 not a material\n");
       },
       "appearance", "is not defined in any material library"},
      {"MissingTexture",
       [](const fs::path& folder, const fs::path&) {
         fs::remove(folder / (std::string(kTile) + ".jpg"));
       },
       "appearance", "not found"},
      {"TruncatedTexture",
       [](const fs::path& folder, const fs::path&) {
         const fs::path jpg = folder / (std::string(kTile) + ".jpg");
         write_text(jpg, cut(jpg, fs::file_size(jpg) / 2));
       },
       "appearance", "end marker is missing"},
      {"FolderWithoutItsObj", [](const fs::path&, const fs::path& obj) { fs::remove(obj); },
       "everything", "no root OBJ"},
  };
  return c;
}

// The district with the case's tile spoiled, in `dir`/d; returns the tile set folder.
fs::path spoiled_district(const BadTile& c, const TempDir& dir) {
  const fs::path d = dir / "d";
  fs::copy(district(), d, fs::copy_options::recursive);
  const fs::path folder = d / "tiles/Data" / kTile;
  c.spoil(folder, folder / (std::string(kTile) + ".obj"));
  if (c.other_user) fs::permissions(dir.path(), fs::perms::all, fs::perm_options::add);
  return d;
}

// `semanticmesh args`, as nobody when the case needs it (the out folders must then be
// theirs to write: made here, open to all).
testing::CommandResult run_as(const BadTile& c, const std::vector<std::string>& args,
                              const std::string& prefix = "") {
  if (!c.other_user || ::geteuid() != 0) {
    if (prefix.empty()) return run_semanticmesh(args);
    return testing::run_shell(prefix + " " + testing::semanticmesh_command(args));
  }
  return testing::run_shell("setpriv --reuid=65534 --regid=65534 --clear-groups " + prefix + " " +
                            testing::semanticmesh_command(args));
}

void open_to_all(const fs::path& dir) {
  fs::create_directories(dir);
  fs::permissions(dir, fs::perms::all);
}

class BadTiles : public ::testing::TestWithParam<BadTile> {};

// Not a bad tile: an OBJ whose last line, whole, has no line end (what exporters that omit
// the final newline write) is read as it is - said, but nothing lost, every building fused.
TEST(BadTiles, ATileWithoutItsFinalNewlineCostsNothing) {
  TempDir dir;
  const fs::path d = dir / "d";
  fs::copy(district(), d, fs::copy_options::recursive);
  const fs::path obj = d / "tiles/Data" / kTile / (std::string(kTile) + ".obj");
  std::string text = read_text(obj);
  ASSERT_EQ(text.back(), '\n');
  text.pop_back();
  write_text(obj, text);
  const auto r = run_semanticmesh(run_args(d, dir / "out"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find(kTile + std::string(".obj")), std::string::npos) << r.err;  // said
  const json report = json::parse(read_text(dir / "out/report.json"));
  EXPECT_EQ(report["tile_problems"], json::array());
  EXPECT_EQ(without_timings(report["buildings"]), without_timings(intact_report()["buildings"]));
}

// `split` takes a tile cut short as `run` does: read up to the cut, listed with the failed
// tiles, the buildings on it incomplete, exit 1.
TEST(BadTiles, SplitSaysATileCutShortAsRunDoes) {
  const auto cut = std::find_if(cases().begin(), cases().end(),
                                [](const BadTile& c) { return c.name == "CutInTheMiddleOfALine"; });
  ASSERT_NE(cut, cases().end());
  TempDir dir;
  const fs::path d = spoiled_district(*cut, dir);
  const auto r =
      run_semanticmesh({"split", "--tiles", (d / "tiles").string(), "--footprints",
                        (d / "footprints.gpkg").string(), "--out", (dir / "split").string()});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cut short"), std::string::npos) << r.err;
  const json report = json::parse(read_text(dir / "split/split.json"));
  EXPECT_EQ(report["failed_tiles"], json::array({kTile}));
  // The buildings the intact run has on the tile: incomplete, or (nothing of them before
  // the cut) without faces.
  size_t incomplete = 0;
  for (const auto& was : intact_report()["buildings"]) {
    if (!on_tile(was)) continue;
    const json* now = building(report, was["id"].get<std::string>());
    if (!now) continue;
    EXPECT_FALSE((*now)["complete"].get<bool>()) << was["id"];
    ++incomplete;
  }
  EXPECT_GE(incomplete, 2u);  // b0003 and b0005 lie across the tile's border
}

TEST_P(BadTiles, CostOnlyTheBuildingsOnTheTile) {
  const BadTile& c = GetParam();
  const json& intact = intact_report();
  // The district is as this test expects: b0006 on the tile alone, b0003 and b0005 across.
  ASSERT_NE(building(intact, "b0006"), nullptr);
  ASSERT_EQ(building(intact, "b0006")->at("tiles"), json::array({kTile}));
  ASSERT_TRUE(on_tile(*building(intact, "b0003")));
  ASSERT_GT(building(intact, "b0003")->at("tiles").size(), 1u);

  TempDir dir;
  const fs::path d = spoiled_district(c, dir);
  const fs::path out = dir / "one";
  if (c.other_user) open_to_all(out);
  const auto r = run_as(c, run_args(d, out));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("run INCOMPLETE"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find(kTile), std::string::npos) << r.err;  // said as it happened
  const json report = json::parse(read_text(out / "report.json"));
  EXPECT_EQ(report["failed_tiles"], json::array({kTile}));
  ASSERT_EQ(report["tile_problems"].size(), 1u);
  const json& problem = report["tile_problems"][0];
  EXPECT_EQ(problem["tile"], kTile);
  EXPECT_EQ(problem["lost"], c.lost);
  EXPECT_NE(problem["reason"].get<std::string>().find(c.reason), std::string::npos) << problem;
  EXPECT_EQ(report["totals"]["placements"], intact["totals"]["placements"]);  // all reported
  EXPECT_TRUE(fs::exists(out / "components.csv"));

  for (const auto& was : intact["buildings"]) {
    const std::string id = was["id"].get<std::string>();
    SCOPED_TRACE(id);
    const json* now = building(report, id);
    if (!on_tile(was)) {  // elsewhere: the same as without the bad tile
      ASSERT_NE(now, nullptr);
      EXPECT_EQ(without_timings(*now), without_timings(was));
      continue;
    }
    const bool alone = was["tiles"].size() == 1;
    if (c.lost == "appearance") {  // the geometry is whole: fused as before, marked
      ASSERT_NE(now, nullptr);
      EXPECT_FALSE((*now)["complete"].get<bool>());
      ASSERT_TRUE(now->contains("appearance_lost"));
      EXPECT_NE((*now)["appearance_lost"][0].get<std::string>().find(kTile), std::string::npos);
      for (size_t k = 0; k < was["components"].size(); ++k)
        EXPECT_EQ((*now)["components"][k]["status"], was["components"][k]["status"]);
      continue;
    }
    if (now == nullptr) {  // nothing of it was read: lost with the tile
      EXPECT_TRUE(alone);
      EXPECT_NE(std::find(report["totals"]["buildings_lost_with_their_tiles"].begin(),
                          report["totals"]["buildings_lost_with_their_tiles"].end(), id),
                report["totals"]["buildings_lost_with_their_tiles"].end());
      continue;
    }
    // Written from what was readable, marked incomplete, its placements failed.
    EXPECT_FALSE((*now)["complete"].get<bool>());
    EXPECT_TRUE(c.lost == "geometry" || !alone);
    for (const auto& comp : (*now)["components"]) {
      EXPECT_EQ(comp["status"], "failed");
      EXPECT_EQ(comp["failure"], "incomplete_building") << comp;
      const std::string why = comp["reason"].get<std::string>();
      EXPECT_NE(why.find(kTile), std::string::npos) << why;  // names the tile
    }
  }
  if (c.lost == "everything") {
    EXPECT_EQ(report["totals"]["buildings_lost_with_their_tiles"], json::array({"b0006"}));
    for (const auto& p : report["placements_without_building"]) {
      if (p["building"] == "b0006") {
        EXPECT_EQ(p["status"], "failed");
        EXPECT_EQ(p["failure"], "tile_unreadable") << p;
        EXPECT_NE(p["reason"].get<std::string>().find(kTile), std::string::npos) << p;
      }
    }
  }

  // Three shards and merge: the report and files of the one process.
  std::vector<std::string> merge = {"merge"};
  for (int k = 0; k < 3; ++k) {
    fs::path part = dir / "s";
    part += std::to_string(k);  // not "s" + to_string(k): GCC 12's false -Wrestrict (PR 105329)
    if (c.other_user) open_to_all(part);
    const auto s =
        run_as(c, run_args(d, part, {"--shard", std::to_string(k) + "/3", "--block-tiles", "3"}));
    EXPECT_LE(s.exit_code, 1) << s.err;
    merge.push_back(part.string());
  }
  merge.insert(merge.end(), {"--out", (dir / "merged").string()});
  const auto merged = run_semanticmesh(merge);
  EXPECT_EQ(merged.exit_code, 1) << merged.err;
  EXPECT_NE(merged.out.find("merge INCOMPLETE"), std::string::npos) << merged.out;
  testing::expect_same_outputs(out, dir / "merged");
}

#ifdef SEMANTICMESH_MPIEXEC
// The same through `run --mpi` on two ranks (label mpi).
TEST_P(BadTiles, UnderMpiGiveTheOneProcessOutputs) {
  const BadTile& c = GetParam();
  TempDir dir;
  const fs::path d = spoiled_district(c, dir);
  if (c.other_user) {
    open_to_all(dir / "one");
    open_to_all(dir / "mpi");
  }
  const auto one = run_as(c, run_args(d, dir / "one"));
  ASSERT_EQ(one.exit_code, 1) << one.err;
  const std::string mpirun = std::string(SEMANTICMESH_MPIEXEC) + " -np 2 --oversubscribe" +
                             (::geteuid() == 0 && !c.other_user ? " --allow-run-as-root" : "");
  const auto r = run_as(
      c, run_args(d, dir / "mpi", {"--mpi", "--block-tiles", "2", "--threads", "1"}), mpirun);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("mpi run INCOMPLETE"), std::string::npos) << r.out;
  testing::expect_same_outputs(dir / "one", dir / "mpi");
}
#endif

// ---------------------------------------------------------------------------------------
// Exceptions where they happen (SEMANTICMESH_FAIL, the debugging aid that makes a named
// part throw), and the size limit.

std::string with_failures(const std::string& at, const std::vector<std::string>& args) {
  return "SEMANTICMESH_FAIL=" + at + " " + testing::semanticmesh_command(args);
}

// The bar: one garbage tile, one tile nobody may read, one building whose fusion
// throws - every other building is written as without them, the report and CSV are whole,
// exit 1; a resume does not loop on what failed.
TEST(Faults, GarbageAndUnreadableTilesAndAThrowingBuildingCostOnlyThemselves) {
  const json& intact = intact_report();
  TempDir dir;
  const fs::path d = dir / "d";
  fs::copy(district(), d, fs::copy_options::recursive);
  write_text(d / "tiles/Data" / kTile / (std::string(kTile) + ".obj"), std::string(3000, '\x07'));
  fs::permissions(d / "tiles/Data/Tile_+000_+002/Tile_+000_+002.obj", fs::perms::none);
  fs::permissions(dir.path(), fs::perms::all, fs::perm_options::add);
  const fs::path out = dir / "out";
  open_to_all(out);
  const std::string as_nobody =
      ::geteuid() == 0 ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const auto r = testing::run_shell("SEMANTICMESH_FAIL=fuse:b0009 " + as_nobody +
                                    testing::semanticmesh_command(run_args(d, out)));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.out.find("run INCOMPLETE"), std::string::npos) << r.out;
  const json report = json::parse(read_text(out / "report.json"));
  EXPECT_EQ(report["failed_tiles"], json::array({kTile, "Tile_+000_+002"}));  // visit order
  EXPECT_EQ(report["totals"]["placements"], intact["totals"]["placements"]);
  const std::string csv = read_text(out / "components.csv");
  EXPECT_EQ(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')),
            intact["totals"]["placements"].get<size_t>() + 1);
  for (const char* id : {"b0001", "b0002", "b0004", "b0008"}) {  // on neither tile
    ASSERT_NE(building(report, id), nullptr) << id;
    EXPECT_EQ(without_timings(*building(report, id)), without_timings(*building(intact, id))) << id;
  }
  const json* thrown = building(report, "b0009");
  ASSERT_NE(thrown, nullptr);  // written as split
  EXPECT_TRUE(fs::exists(out / (*thrown)["file"].get<std::string>()));
  for (const auto& c : (*thrown)["components"]) {
    EXPECT_EQ(c["status"], "failed");
    EXPECT_EQ(c["failure"], "internal_error") << c;
  }
  EXPECT_FALSE(building(report, "b0007")->at("complete").get<bool>());  // on the unreadable tile
  EXPECT_EQ(report["totals"]["buildings_lost_with_their_tiles"], json::array({"b0006"}));
  // --resume (the injection gone) keeps what is done and ends; the tiles are still bad.
  const auto again =
      testing::run_shell(as_nobody + testing::semanticmesh_command(run_args(d, out, {"--resume"})));
  EXPECT_EQ(again.exit_code, 1) << again.err;
  EXPECT_EQ(json::parse(read_text(out / "report.json"))["buildings"], report["buildings"]);
}

// A building whose writing throws leaves no file and is listed as not written; --resume
// writes it and the run completes.
TEST(Faults, ABuildingWhoseWritingThrowsIsWrittenByTheResume) {
  TempDir dir;
  const fs::path out = dir / "out";
  const auto r = testing::run_shell(with_failures("write:b0004", run_args(district(), out)));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("building b0004: internal error while writing it"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(out / "buildings/b0004.obj"));
  const json report = json::parse(read_text(out / "report.json"));
  EXPECT_EQ(report["totals"]["buildings_not_written"], json::array({"b0004"}));
  size_t not_written = 0;
  for (const auto& p : report["placements_without_building"]) {
    if (p["building"] != "b0004") continue;
    ++not_written;
    EXPECT_EQ(p["status"], "failed");
    EXPECT_EQ(p["failure"], "building_not_written") << p;
  }
  EXPECT_GT(not_written, 0u);
  const auto again = run_semanticmesh(run_args(district(), out, {"--resume"}));
  EXPECT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("run complete"), std::string::npos) << again.out;
  EXPECT_EQ(without_timings(*building(json::parse(read_text(out / "report.json")), "b0004")),
            without_timings(*building(intact_report(), "b0004")));
}

// Running out of memory in one building fails that building only.
TEST(Faults, OutOfMemoryInOneBuildingFailsThatBuildingOnly) {
  TempDir dir;
  const fs::path out = dir / "out";
  const auto r = testing::run_shell(with_failures("fuse:b0002:oom", run_args(district(), out)));
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("building b0002: internal error while fusing the building: out of memory "
                       "(std::bad_alloc)"),
            std::string::npos)
      << r.err;
  const json report = json::parse(read_text(out / "report.json"));
  for (const auto& was : intact_report()["buildings"]) {
    const json* now = building(report, was["id"].get<std::string>());
    ASSERT_NE(now, nullptr);
    if (was["id"] != "b0002") {
      EXPECT_EQ(without_timings(*now), without_timings(was));
      continue;
    }
    EXPECT_EQ((*now)["faces_out"], was["faces_in"]);  // written as split
    for (const auto& c : (*now)["components"]) {
      EXPECT_EQ(c["status"], "failed");
      EXPECT_EQ(c["failure"], "internal_error") << c;
    }
  }
  // As shards and their merge: the merged run is incomplete too (the exception is in no
  // record, only in the shard's manifest), and its report is the one process's.
  std::vector<std::string> merge = {"merge"};
  for (int k = 0; k < 3; ++k) {
    fs::path part = dir / "s";
    part += std::to_string(k);
    const auto s = testing::run_shell(with_failures(
        "fuse:b0002:oom",
        run_args(district(), part, {"--shard", std::to_string(k) + "/3", "--block-tiles", "3"})));
    EXPECT_LE(s.exit_code, 1) << s.err;
    merge.push_back(part.string());
  }
  merge.insert(merge.end(), {"--out", (dir / "merged").string()});
  const auto m = run_semanticmesh(merge);
  EXPECT_EQ(m.exit_code, 1) << m.err;
  EXPECT_NE(m.out.find("merge INCOMPLETE"), std::string::npos) << m.out;
  EXPECT_EQ(without_timings(json::parse(read_text(dir / "merged/report.json"))),
            without_timings(report));
}

// A tile whose reading or splitting throws costs its buildings, as an unreadable one.
TEST(Faults, ATileWhoseLoadOrSplitThrowsIsAFailedTile) {
  for (const std::string stage : {"load", "split"}) {
    SCOPED_TRACE(stage);
    TempDir dir;
    const fs::path out = dir / "out";
    const auto r = testing::run_shell(
        with_failures(stage + ":" + std::string(kTile), run_args(district(), out)));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    const json report = json::parse(read_text(out / "report.json"));
    EXPECT_EQ(report["failed_tiles"], json::array({kTile}));
    EXPECT_NE(report["tile_problems"][0]["reason"].get<std::string>().find("internal error"),
              std::string::npos);
    EXPECT_EQ(report["totals"]["buildings_lost_with_their_tiles"], json::array({"b0006"}));
    EXPECT_EQ(without_timings(*building(report, "b0001")),
              without_timings(*building(intact_report(), "b0001")));
  }
}

// Larger than --max-building-faces: written as split, its placements failed as too large.
TEST(Faults, ABuildingOverTheFaceLimitIsWrittenAsSplit) {
  TempDir dir;
  const fs::path out = dir / "out";
  const json& intact = intact_report();
  const auto r = run_semanticmesh(run_args(district(), out, {"--max-building-faces", "1500"}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const json report = json::parse(read_text(out / "report.json"));
  size_t skipped = 0;
  for (const auto& was : intact["buildings"]) {
    const json* now = building(report, was["id"].get<std::string>());
    ASSERT_NE(now, nullptr);
    if (was["faces_in"].get<size_t>() <= 1500) {
      EXPECT_EQ(without_timings(*now), without_timings(was));
      continue;
    }
    ++skipped;
    EXPECT_EQ((*now)["faces_out"], was["faces_in"]);  // as split
    for (const auto& c : (*now)["components"]) {
      EXPECT_EQ(c["status"], "failed");
      EXPECT_EQ(c["failure"], "too_large") << c;
      EXPECT_NE(c["reason"].get<std::string>().find("skipped: too large: the building has " +
                                                    std::to_string(was["faces_in"].get<size_t>()) +
                                                    " faces"),
                std::string::npos);
    }
  }
  EXPECT_GT(skipped, 0u);
}

INSTANTIATE_TEST_SUITE_P(Kinds, BadTiles, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<BadTile>& i) { return i.param.name; });

}  // namespace
}  // namespace semanticmesh
