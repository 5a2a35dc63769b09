// The district job (`semanticmesh run`) over broken inputs (issue 11): for each, what the
// README promises - the message (file and line, or the placement's id, and the reason),
// the exit code, the rest of the job still done, the report listing what was skipped -
// and never a signal, a hang or a half-written output left as if complete.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "run_outputs.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::CommandResult;
using testing::read_text;
using testing::run_semanticmesh;
using testing::TempDir;
using testing::write_text;

// Four buildings on 40 m tiles: three of them lie across a tile seam (x = 512040 or
// y = 3456040). Made once per ctest run (testing::shared_output).
const fs::path& district() {
  return testing::shared_district("four_buildings", {"--buildings", "4", "--tile-size", "40"});
}

struct Inputs {
  fs::path tiles = district() / "tiles";
  fs::path footprints = district() / "footprints.gpkg";
  fs::path placements = district() / "placements.geojson";
  fs::path library = district() / "components";
};

std::vector<std::string> run_args(const Inputs& in, const fs::path& out) {
  return {"run",
          "--tiles",
          in.tiles.string(),
          "--footprints",
          in.footprints.string(),
          "--placements",
          in.placements.string(),
          "--library",
          in.library.string(),
          "--out",
          out.string()};
}

CommandResult run(const Inputs& in, const fs::path& out, std::vector<std::string> extra = {}) {
  std::vector<std::string> args = run_args(in, out);
  args.insert(args.end(), extra.begin(), extra.end());
  return run_semanticmesh(args);
}

void expect_says(const CommandResult& r, const std::string& what) {
  EXPECT_NE((r.out + r.err).find(what), std::string::npos) << "expected \"" << what << "\" in\n"
                                                           << r.out << r.err;
}

// What a report says became of a placement.
struct Outcome {
  std::string status, failure, reason;
  bool operator==(const Outcome&) const = default;
};
void PrintTo(const Outcome& o, std::ostream* os) {
  *os << o.status << " (" << o.failure << "): " << o.reason;
}

// Every placement of a report: id -> its outcome.
std::map<std::string, Outcome> statuses(const json& report) {
  std::map<std::string, Outcome> out;
  auto add = [&](const json& c) {
    out[c["id"].get<std::string>()] = {c["status"].get<std::string>(),
                                       c["failure"].get<std::string>(),
                                       c["reason"].get<std::string>()};
  };
  for (const json& b : report["buildings"]) {
    for (const json& c : b["components"])
      add(c);
  }
  for (const json& c : report["placements_without_building"])
    add(c);
  return out;
}

json placements_file() {
  return json::parse(read_text(district() / "placements.geojson"));
}

// The district's footprints as GeoJSON text (EPSG:32650), each feature passed through
// `edit` (its properties and polygon rings) first.
std::string footprints_geojson(
    const std::function<void(json& properties, json& rings)>& edit = nullptr) {
  const Result<FootprintSet> set = io::read_footprints(district() / "footprints.gpkg");
  EXPECT_TRUE(set.ok());
  json fc = {{"type", "FeatureCollection"},
             {"crs", {{"type", "name"}, {"properties", {{"name", "urn:ogc:def:crs:EPSG::32650"}}}}},
             {"features", json::array()}};
  for (const Footprint& f : set->footprints) {
    json rings = json::array();
    for (const auto& poly : f.polygons) {
      json ring = json::array();
      for (const Point2& p : poly.outer)
        ring.push_back({p[0], p[1]});
      ring.push_back(ring.front());
      rings.push_back(ring);
    }
    json props = {{"id", f.id}};
    if (edit) edit(props, rings);
    fc["features"].push_back({{"type", "Feature"},
                              {"properties", props},
                              {"geometry", {{"type", "Polygon"}, {"coordinates", rings}}}});
  }
  return fc.dump();
}

// ---------------------------------------------------------------------------- tile set

TEST(BadRunInputs, MetadataXmlProblemsNameTheFileAndLineAndWriteNoReport) {
  struct Case {
    const char* name;
    const char* xml;  // null: no metadata.xml
    std::string says;
  };
  const std::string head =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<ModelMetadata version=\"1\">\n";
  const Case cases[] = {
      {"missing", nullptr,
       "metadata.xml: error: not found: a ContextCapture tile set folder holds metadata.xml"},
      {"malformed", "<?xml version=\"1.0\"?>\n<ModelMetadata>\n\t<SRS>EPSG:32650</SRS\n",
       "metadata.xml:3: error: end tag </SRS> is not closed by '>'"},
      {"unknown_srs", "\t<SRS>EPSG:999999</SRS>\n\t<SRSOrigin>512000,3456000,0</SRSOrigin>\n",
       "metadata.xml:3: error: <SRS>: PROJ does not know the CRS 'EPSG:999999'"},
      {"origin_two_numbers", "\t<SRS>EPSG:32650</SRS>\n\t<SRSOrigin>512000,3456000</SRSOrigin>\n",
       "metadata.xml:4: error: <SRSOrigin>: invalid origin '512000,3456000': expected three "
       "finite numbers x,y,z (got 2 values)"},
  };
  TempDir dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path tiles = dir / c.name;
    fs::create_directories(tiles);
    fs::create_directory_symlink(district() / "tiles" / "Data", tiles / "Data");
    if (c.xml) {
      const std::string text = std::string(c.xml).starts_with("<?xml")
                                   ? std::string(c.xml)
                                   : head + c.xml + "</ModelMetadata>\n";
      write_text(tiles / "metadata.xml", text);
    }
    Inputs in;
    in.tiles = tiles;
    const fs::path out = dir / (std::string(c.name) + "_out");
    const CommandResult r = run(in, out);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    expect_says(r, tiles.string() + "/" + c.says);
    // Nothing but GDAL's own voice would say more: no raw "ERROR 1:" lines.
    EXPECT_EQ(r.err.find("ERROR 1"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "report.json"));
    EXPECT_FALSE(fs::exists(out / "buildings"));
  }
}

// ---------------------------------------------------------------------------- footprints

TEST(BadRunInputs, FootprintsEmptyOrWithoutIdFieldAreRefused) {
  TempDir dir;
  Inputs in;
  in.footprints = dir / "empty.geojson";
  write_text(in.footprints, R"({"type": "FeatureCollection", "features": []})");
  CommandResult r = run(in, dir / "o1");
  EXPECT_EQ(r.exit_code, 1);
  expect_says(r, in.footprints.string() +
                     ": error: no usable building footprint (the layer is empty); nothing to "
                     "split the tiles by");
  EXPECT_FALSE(fs::exists(dir / "o1" / "report.json"));

  in.footprints = dir / "no_id.geojson";
  write_text(in.footprints, footprints_geojson([](json& props, json&) {
               props = {{"name", props["id"]}};
             }));
  r = run(in, dir / "o2");
  EXPECT_EQ(r.exit_code, 1);
  expect_says(r, in.footprints.string() +
                     ": error: layer 'no_id' has no field 'id' (fields: name); name the id "
                     "field (semanticmesh: --id-field)");
  EXPECT_FALSE(fs::exists(dir / "o2" / "report.json"));
  // ... which is the way out.
  r = run(in, dir / "o3", {"--id-field", "name"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// A bow-tie is repaired, a ring of two points skipped: the report says both, the skipped
// building's placements are rejected with its reason, and every other building is done.
TEST(BadRunInputs, InvalidFootprintsAreRepairedOrSkippedAndReported) {
  TempDir dir;
  Inputs in;
  in.footprints = dir / "broken.geojson";
  write_text(in.footprints, footprints_geojson([](json& props, json& rings) {
               json& ring = rings[0];
               if (props["id"] == "b0001") std::swap(ring[1], ring[2]);  // self-intersecting
               if (props["id"] == "b0002") ring = {ring[0], ring[1], ring[0]};
             }));
  const CommandResult r = run(in, dir / "o");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string file = in.footprints.string();
  expect_says(r, file + ": warning: footprint b0002: skipped: a ring has 2 distinct points");
  expect_says(r, file + ": warning: footprint b0001: invalid geometry (Self-intersection");
  const json report = json::parse(read_text(dir / "o" / "report.json"));
  std::string warnings;
  for (const json& w : report["input_warnings"])
    warnings += w.get<std::string>() + "\n";
  EXPECT_NE(warnings.find("footprint b0002: skipped: a ring has 2 distinct points"),
            std::string::npos)
      << warnings;
  EXPECT_NE(warnings.find("footprint b0001: invalid geometry"), std::string::npos) << warnings;
  // Every placement of the file is in the report; b0002's rejected with the reason.
  const auto all = statuses(report);
  EXPECT_EQ(all.size(), placements_file()["features"].size());
  std::map<std::string, size_t> fused_by_building;
  for (const auto& [id, s] : all) {
    const std::string building = id.substr(0, 5);
    if (building == "b0002") {
      EXPECT_EQ(s, (Outcome{"rejected", "footprint_left_out",
                            "footprint b0002 was left out of " + file +
                                ": a ring has 2 distinct points, at least 3 needed"}))
          << id;
    }
    if (s.status == "fused") ++fused_by_building[building];
  }
  EXPECT_GT(fused_by_building["b0003"], 10u);
  EXPECT_GT(fused_by_building["b0004"], 10u);
  EXPECT_EQ(report["totals"]["buildings"], 3);
}

// Footprints in WGS84 over tiles in UTM are reprojected: the same buildings, the same
// statuses for every placement as with the district's own footprints.
TEST(BadRunInputs, FootprintsInAnotherCrsAreReprojected) {
  TempDir dir;
  const CommandResult s =
      run_semanticmesh({"synth", "--out", (dir / "d").string(), "--buildings", "4", "--tile-size",
                        "40", "--footprint-crs", "EPSG:4326"});
  ASSERT_EQ(s.exit_code, 0) << s.err;
  Inputs in;
  in.footprints = dir / "d" / "footprints.gpkg";
  const CommandResult r = run(in, dir / "o");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const CommandResult ref = run(Inputs{}, dir / "ref");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const auto a = statuses(json::parse(read_text(dir / "o" / "report.json")));
  const auto b = statuses(json::parse(read_text(dir / "ref" / "report.json")));
  EXPECT_EQ(a.size(), b.size());
  size_t same = 0;
  for (const auto& [id, st] : b)
    same += a.count(id) && a.at(id).status == st.status;
  EXPECT_EQ(same, b.size());
}

// ---------------------------------------------------------------------------- placements

// The district's placements with bad ones among them, each in a place of its own (the
// originals near them are left out, but for the one meant to overlap another).
struct BadPlacements {
  std::string text;                 // the GeoJSON, one feature per line
  size_t features = 0;              // in the file
  int64_t nan_line = 0;             // the line holding NaN
  std::set<std::string> originals;  // ids of the district's placements kept
};

double horizontal_distance(const json& a, const json& b) {
  return std::hypot(a[0].get<double>() - b[0].get<double>(),
                    a[1].get<double>() - b[1].get<double>());
}

BadPlacements bad_placements() {
  const json file = placements_file();
  auto south_window = [&](const std::string& building, size_t skip) {
    for (const json& f : file["features"]) {
      const json& p = f["properties"];
      if (p["building"] == building && p["component"] == "window" &&
          p["normal"][1].get<double>() < -0.9 && skip-- == 0)
        return f;
    }
    ADD_FAILURE() << "no south window on " << building;
    return json();
  };
  const json w2 = south_window("b0002", 0), w2b = south_window("b0002", 3),
             w3 = south_window("b0003", 0);
  std::vector<json> crafted;
  auto variant = [&](const json& base, const std::string& id, auto edit) {
    json f = base;
    f["properties"]["id"] = id;
    f["properties"].erase("expect");
    edit(f["properties"], f["geometry"]["coordinates"]);
    crafted.push_back(f);
  };
  auto same = [](json&, json&) {};
  variant(w2, "good", same);
  variant(w2, "unknown", [](json& p, json&) { p["component"] = "chimney"; });
  variant(w2, "nan", [](json& p, json&) { p["normal"] = {0.123456, -1, 0}; });  // NaN below
  variant(w2, "zero", [](json& p, json&) { p["width"] = 0.0; });
  variant(w2, "absurd", [](json& p, json&) { p["width"] = 40.0; });
  variant(w2b, "inward", [](json& p, json&) {
    for (auto& x : p["normal"])
      x = -x.get<double>();
  });
  variant(w2, "outside", [](json& p, json& c) {
    p.erase("building");
    c[1] = c[1].get<double>() - 30;
  });
  variant(w2, "overlap", [](json&, json& c) { c[0] = c[0].get<double>() + 0.5; });
  // b0003's south wall crosses the tile seam x = 512040; b0002's corner is at x = 512064.11.
  variant(w3, "seam", [](json&, json& c) { c[0] = 512040.0; });
  variant(w2, "corner", [](json&, json& c) { c[0] = 512064.10768; });
  variant(w2, "", [](json& p, json&) { p.erase("id"); });

  BadPlacements out;
  std::string text =
      R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32650"}},"features":[)";
  int64_t line = 1;
  auto add = [&](const json& f) {
    text += out.features++ ? ",\n" : "\n";
    ++line;
    std::string feature = f.dump();
    const size_t nan = feature.find("0.123456");
    if (nan != std::string::npos) {
      feature.replace(nan, 8, "NaN");
      out.nan_line = line;
    }
    text += feature;
  };
  for (const json& f : file["features"]) {
    bool near_crafted = false;
    for (const json& c : crafted) {
      if (c["properties"].value("id", "") != "overlap" &&
          horizontal_distance(f["geometry"]["coordinates"], c["geometry"]["coordinates"]) < 2.5)
        near_crafted = true;
    }
    if (near_crafted) continue;
    out.originals.insert(f["properties"]["id"].get<std::string>());
    add(f);
  }
  for (const json& c : crafted)
    add(c);
  out.text = text + "\n]}\n";
  return out;
}

TEST(BadRunInputs, EveryBadPlacementIsRejectedWithItsReasonAndTheRestIsFused) {
  TempDir dir;
  const BadPlacements bad = bad_placements();
  Inputs in;
  in.placements = dir / "placements.geojson";
  write_text(in.placements, bad.text);
  const CommandResult r = run(in, dir / "o");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string file = in.placements.string();
  expect_says(r,
              file + ":" + std::to_string(bad.nan_line) + ": warning: NaN or Infinity is not JSON");
  expect_says(r, file +
                     ": warning: placement nan: skipped: normal: expected 3 numbers, element "
                     "0 is NaN (not finite)");
  expect_says(r, file + ": warning: placement features[" + std::to_string(bad.features - 1) +
                     "]: skipped: no id");

  const json report = json::parse(read_text(dir / "o" / "report.json"));
  const auto all = statuses(report);
  EXPECT_EQ(all.size(), bad.features);
  EXPECT_EQ(report["totals"]["placements"], bad.features);
  const std::map<std::string, Outcome> expected = {
      {"good", {"fused", "none", ""}},
      {"unknown",
       {"rejected", "unknown_component", "unknown component 'chimney' (not in the library)"}},
      {"nan",
       {"rejected", "unreadable_placement",
        "unreadable in " + file + ": normal: expected 3 numbers, element 0 is NaN (not finite)"}},
      {"zero",
       {"rejected", "absurd_size",
        "absurd size: width 0 m for a window of 1.2 m (a placement may be 0.25 to 4 times the "
        "library's size)"}},
      {"absurd",
       {"rejected", "absurd_size",
        "absurd size: width 40 m for a window of 1.2 m (a placement may be 0.25 to 4 times the "
        "library's size)"}},
      {"inward", {"rejected", "normal_into_the_building", "the normal points into the building"}},
      {"outside", {"rejected", "on_no_footprint", "on no footprint"}},
      {"seam", {"fused", "none", ""}},

      {"features[" + std::to_string(bad.features - 1) + "]",
       {"rejected", "unreadable_placement", "unreadable in " + file + ": no id (a string)"}},
  };
  for (const auto& [id, want] : expected) {
    ASSERT_TRUE(all.count(id)) << id;
    EXPECT_EQ(all.at(id), want) << id;
  }
  // Past the building's corner a third of the rim runs in the air.
  ASSERT_TRUE(all.count("corner"));
  EXPECT_EQ(all.at("corner").status, "rejected");
  EXPECT_EQ(all.at("corner").failure, "crosses_a_sharp_edge");
  EXPECT_TRUE(all.at("corner").reason.ends_with(" m from any face)"))  // says how much
      << all.at("corner").reason;
  ASSERT_TRUE(all.count("overlap"));
  EXPECT_EQ(all.at("overlap").status, "rejected");
  EXPECT_EQ(all.at("overlap").failure, "overlaps_a_component");
  EXPECT_TRUE(all.at("overlap").reason.starts_with("overlaps window_"))  // names the one there
      << all.at("overlap").reason;
  // The seam placement's building lies on two tiles, welded into one mesh.
  for (const json& b : report["buildings"]) {
    if (b["id"] == "b0003") {
      EXPECT_GE(b["tiles"].size(), 2u);
    }
  }
  // The rest of the job: the district's own placements fused as without the bad ones.
  size_t fused = 0;
  for (const std::string& id : bad.originals)
    fused += all.count(id) && all.at(id).status == "fused";
  EXPECT_GE(static_cast<double>(fused), 0.97 * static_cast<double>(bad.originals.size()));
  EXPECT_EQ(report["totals"]["buildings"], 4);
}

// ---------------------------------------------------------------------------- library

// Three broken components beside the district's: each left out with the reason, the
// placements naming them rejected, every other placement fused as usual.
TEST(BadRunInputs, BrokenLibraryComponentsAreLeftOutAndTheRestIsFused) {
  TempDir dir;
  Inputs in;
  in.library = dir / "library";
  fs::copy(district() / "components", in.library);
  // A closed box (no boundary), a ring strip (two boundaries), a rim with a fin on it
  // (an edge of three faces).
  write_text(in.library / "closed.obj",
             "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\nv -0.5 -0.5 0.2\n"
             "v 0.5 -0.5 0.2\nv 0.5 0.5 0.2\nv -0.5 0.5 0.2\nf 1 3 2\nf 1 4 3\nf 5 6 7\n"
             "f 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  write_text(in.library / "two_rims.obj",
             "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\nv -0.2 -0.2 0.1\n"
             "v 0.2 -0.2 0.1\nv 0.2 0.2 0.1\nv -0.2 0.2 0.1\nf 1 2 6\nf 1 6 5\nf 2 3 7\n"
             "f 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  write_text(in.library / "fin.obj",
             "v -0.5 -0.5 0\nv 0.5 -0.5 0\nv 0.5 0.5 0\nv -0.5 0.5 0\nv 0 0 0.1\nv 0 0.3 0.4\n"
             "f 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\nf 3 5 6\n");
  json manifest = json::parse(read_text(in.library / "manifest.json"));
  for (const char* name : {"closed", "two_rims", "fin"}) {
    manifest["components"].push_back({{"name", name},
                                      {"semantic", "Window"},
                                      {"size", {1.0, 1.0, 0.2}},
                                      {"mesh", std::string(name) + ".obj"}});
  }
  write_text(in.library / "manifest.json", manifest.dump(1));
  // The district's placements, three of its windows renamed to the broken components.
  json placements = placements_file();
  std::map<std::string, std::string> renamed;  // placement id -> component
  const char* broken[] = {"closed", "two_rims", "fin"};
  size_t k = 0;
  for (json& f : placements["features"]) {
    if (k < 3 && f["properties"]["component"] == "window" &&
        f["properties"]["building"] == "b0003") {
      f["properties"]["component"] = broken[k];
      renamed[f["properties"]["id"].get<std::string>()] = broken[k++];
    }
  }
  in.placements = dir / "placements.geojson";
  write_text(in.placements, placements.dump());

  const CommandResult r = run(in, dir / "o");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string m = (in.library / "manifest.json").string() + ": warning: component '";
  expect_says(r, m + "closed' mesh 'closed.obj' must have exactly one boundary loop (the rim "
                     "that meets the facade), it has 0; left out");
  expect_says(r, m + "two_rims' mesh 'two_rims.obj' must have exactly one boundary loop (the rim "
                     "that meets the facade), it has 2; left out");
  expect_says(r, m + "fin' mesh 'fin.obj' must have exactly one boundary loop");
  expect_says(r, "must be manifold, it has 1 non-manifold edge");
  const json report = json::parse(read_text(dir / "o" / "report.json"));
  EXPECT_EQ(report["input_warnings"].size(), 3u) << report["input_warnings"].dump(1);
  const auto all = statuses(report);
  EXPECT_EQ(all.size(), placements["features"].size());
  size_t fused = 0;
  for (const auto& [id, st] : all) {
    if (renamed.count(id)) {
      EXPECT_EQ(st, (Outcome{"rejected", "unknown_component",
                             "unknown component '" + renamed[id] + "' (not in the library)"}))
          << id;
    }
    fused += st.status == "fused";
  }
  EXPECT_GE(static_cast<double>(fused), 0.97 * static_cast<double>(all.size() - 3));
}

// ---------------------------------------------------------------------------- outputs

TEST(BadRunInputs, AnOutputFolderThatCannotBeMadeIsAnError) {
  TempDir dir;
  write_text(dir / "file", "not a folder\n");
  const CommandResult r = run(Inputs{}, dir / "file" / "out");
  EXPECT_EQ(r.exit_code, 1);
  expect_says(r, (dir / "file").string() +
                     ": error: cannot create the folder: a file of that name is there");
}

// A file system of our own (a tmpfs in a user and mount namespace: no root needed, and
// root's permission to write anywhere does not hide the failure), or a skip saying why.
bool can_mount_tmpfs() {
  static const bool yes = [] {
    TempDir dir;
    const CommandResult r = testing::run_shell(
        "unshare -Urm sh -c " + testing::shell_quote("mount -t tmpfs -o size=64k none " +
                                                     testing::shell_quote(dir.path().string())));
    return r.exit_code == 0;
  }();
  return yes;
}

TEST(BadRunInputs, AReadOnlyOutputFolderIsAnError) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "unshare -Urm cannot mount a tmpfs here";
  TempDir dir;
  const std::string run_cmd = testing::semanticmesh_command(run_args(Inputs{}, dir / "ro" / "out"));
  fs::create_directories(dir / "ro");
  const CommandResult r = testing::run_shell(
      "unshare -Urm sh -c " +
      testing::shell_quote("mount -t tmpfs -o ro,size=1m none " +
                           testing::shell_quote((dir / "ro").string()) + " && " + run_cmd));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  expect_says(r, (dir / "ro" / "out").string() +
                     ": error: cannot create the folder: Read-only file system");
}

// The disk fills up mid-run: the files that are there are whole (byte for byte the ones
// a run with room writes), nothing of a building is left half written, the report says
// what was not written, and --resume once there is room again completes the run.
TEST(BadRunInputs, ADiskThatFillsUpLosesNothingAndResumeCompletesTheRun) {
  if (!can_mount_tmpfs()) GTEST_SKIP() << "unshare -Urm cannot mount a tmpfs here";
  TempDir dir;
  const CommandResult ref = run(Inputs{}, dir / "ref");
  ASSERT_EQ(ref.exit_code, 0) << ref.err;
  const fs::path mnt = dir / "mnt", out = mnt / "out";
  fs::create_directories(mnt);
  const std::string q = testing::shell_quote(mnt.string());
  auto first = run_args(Inputs{}, out);
  auto resume = first;
  resume.push_back("--resume");
  // 3 MB: the remainders and some buildings fit, never b0002 (4 MB alone). Then room,
  // and a resume.
  const std::string script =
      "mount -t tmpfs -o size=3m none " + q + " || exit 99\n" +
      testing::semanticmesh_command(first) + " > " + q + "/../first.out 2> " + q +
      "/../first.err\necho $? > " + q + "/../first.rc\n" + "cp -a " + q + " " +
      testing::shell_quote((dir / "after_full").string()) + "\n" + "mount -o remount,size=64m " +
      q + " || exit 98\n" + testing::semanticmesh_command(resume) + " || exit 97\n" + "cp -a " +
      testing::shell_quote(out.string()) + " " + testing::shell_quote((dir / "resumed").string()) +
      "\n";
  const CommandResult r = testing::run_shell("unshare -Urm sh -c " + testing::shell_quote(script));
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const CommandResult full{std::stoi(read_text(dir / "first.rc")), read_text(dir / "first.out"),
                           read_text(dir / "first.err")};
  EXPECT_EQ(full.exit_code, 1) << full.out << full.err;
  expect_says(full, "No space left on device");
  expect_says(full, "run INCOMPLETE");
  // What the full disk holds: whole files only, each the same as the run with room wrote.
  size_t whole = 0;
  const fs::path after = dir / "after_full" / "out";
  for (const auto& e : fs::recursive_directory_iterator(after)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), after).generic_string();
    EXPECT_FALSE(rel.ends_with(".part")) << rel;
    if (rel == "journal.jsonl" || rel == "report.json" || rel == "components.csv") continue;
    EXPECT_EQ(read_text(e.path()), read_text(dir / "ref" / rel)) << rel;
    ++whole;
  }
  EXPECT_GT(whole, 0u);
  // A building is all there or not there: an .obj and its .mtl together.
  for (const auto& e : fs::directory_iterator(after / "buildings")) {
    if (e.path().extension() == ".mtl") {
      EXPECT_TRUE(fs::exists(fs::path(e.path()).replace_extension(".obj"))) << e.path();
    }
  }
  if (fs::exists(after / "report.json")) {
    const json report = json::parse(read_text(after / "report.json"));
    const json& unwritten = report["totals"]["buildings_not_written"];
    EXPECT_NE(std::find(unwritten.begin(), unwritten.end(), "b0002"), unwritten.end());
    const auto all = statuses(report);
    EXPECT_EQ(all.size(), placements_file()["features"].size());
    for (const auto& [id, st] : all) {
      if (id.starts_with("b0002")) {
        EXPECT_EQ(st.status, "failed") << id;
        EXPECT_EQ(st.failure, "building_not_written") << id;
        EXPECT_NE(st.reason.find("No space left on device"), std::string::npos) << st.reason;
      }
    }
  } else {
    expect_says(full, "report.json and components.csv could not be written");
  }
  testing::expect_same_outputs(dir / "resumed", dir / "ref");
}

}  // namespace
}  // namespace semanticmesh
