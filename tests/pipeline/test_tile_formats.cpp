// The same district delivered as OBJ, OSGB and 3D Tiles gives the same buildings and the
// same fusion results (issue 23). The OSGB and 3D Tiles sets are written from the
// reference run's OBJ tiles by other software: osgconv (OpenSceneGraph) with a
// ContextCapture-style PagedLOD tree, and gltfpack / 3d-tiles-tools (npm) from the tiles
// re-expressed in an ENU frame (tests/support/make_3dtiles_tileset.sh).

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "face_match.hpp"
#include "run_outputs.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/obj.hpp"
#include "test_support.hpp"
#include "tile_format_sets.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using testing::osgb_tiles;
using testing::read_text;
using testing::reference;
using testing::run_semanticmesh;
using testing::tiles3d_sets;

// `run` as the reference run was made (or `split` of the same tiles with the same
// footprints: command "split"), on other tiles.
fs::path job_on(const std::string& name, const std::string& command, const fs::path& tiles,
                const std::vector<std::string>& more = {}) {
  return testing::shared_output(
             name,
             [&](const fs::path& to) {
               const fs::path& d = reference().district;
               std::vector<std::string> args =
                   command == "run" ? testing::district_run_args(d, to / "out", {"--threads", "2"})
                                    : std::vector<std::string>{"split",
                                                               "--tiles",
                                                               "",
                                                               "--footprints",
                                                               (d / "footprints.gpkg").string(),
                                                               "--out",
                                                               (to / "out").string()};
               args[2] = tiles.string();
               args.insert(args.end(), more.begin(), more.end());
               const testing::CommandResult r = run_semanticmesh(args);
               EXPECT_EQ(r.exit_code, 0) << r.err;
               return r.exit_code == 0;
             }) /
         "out";
}

const std::vector<std::string> kReferenceFrame = {"--srs", "EPSG:32650", "--origin",
                                                  "512000,3456000,0"};

// Per placement id: its status and failure kind.
std::map<std::string, std::string> outcomes(const fs::path& out) {
  const nlohmann::json report = nlohmann::json::parse(read_text(out / "report.json"));
  std::map<std::string, std::string> m;
  for (const auto& b : report["buildings"])
    for (const auto& c : b["components"])
      m[c["id"].get<std::string>()] =
          c["status"].get<std::string>() + " " + c["failure"].get<std::string>();
  return m;
}

// The buildings `split` cut from the OBJ tiles, with the same faces within 1 mm in `out`,
// in the CRS (each building OBJ is written around its own origin: "# SRSOrigin").
void expect_same_buildings(const fs::path& out) {
  const fs::path ref = job_on("buildings_6_split", "split", reference().district / "tiles");
  size_t buildings = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(ref / "buildings")) {
    if (e.path().extension() != ".obj") continue;
    ++buildings;
    SCOPED_TRACE(e.path().filename().string());
    Result<MeshSoup> want = io::read_obj(e.path());
    Result<MeshSoup> got = io::read_obj(out / "buildings" / e.path().filename());
    ASSERT_TRUE(want.ok() && got.ok());
    ASSERT_TRUE(want->frame && got->frame);
    EXPECT_EQ(got->frame->crs, want->frame->crs);
    for (MeshSoup* soup : {&*want, &*got})
      for (Vec3& p : soup->positions)
        p = add(p, soup->frame->origin);
    // Texture coordinates too: Draco's are quantized to 16 bits.
    EXPECT_TRUE(testing::same_faces(*want, *got, 1e-3, 1e-4));
  }
  EXPECT_EQ(buildings, 6u);
}

// The reference run's outcome for every placement. OSGB and glTF store float32 positions
// (up to 8 micrometres from the OBJ's 6 decimals here) and weld the positions that then
// coincide, so a gate right at its threshold may decide otherwise: at most 1% of the
// placements may differ, each said.
void expect_same_fusion(const fs::path& out) {
  const std::map<std::string, std::string> want = outcomes(reference().out), got = outcomes(out);
  ASSERT_EQ(got.size(), want.size());
  size_t differ = 0;
  for (const auto& [id, outcome] : want) {
    if (got.at(id) == outcome) continue;
    ++differ;
    std::cout << "  " << id << ": " << outcome << " with OBJ tiles, " << got.at(id) << " here\n";
  }
  EXPECT_LE(differ, want.size() / 100) << differ << " of " << want.size() << " differ";
}

// Every texture a building's materials name was written out (OSGB and glTF embed them)
// and is a whole image.
void expect_textures_kept(const fs::path& out) {
  size_t textures = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(out / "buildings")) {
    if (e.path().extension() != ".mtl") continue;
    std::istringstream in(read_text(e.path()));
    for (std::string line; std::getline(in, line);) {
      if (!line.starts_with("map_Kd ")) continue;
      const fs::path image = e.path().parent_path() / line.substr(7);
      EXPECT_EQ(io::image_problem(image), "") << image;
      ++textures;
    }
  }
  EXPECT_GE(textures, 6u);  // a texture at least per building
}

TEST(TileFormats, OsgbGivesTheSameBuildings) {
  expect_same_buildings(job_on("buildings_6_osgb_split", "split", osgb_tiles() / "tiles"));
}

TEST(TileFormats, OsgbGivesTheSameFusionResults) {
  const fs::path out = job_on("buildings_6_osgb_run", "run", osgb_tiles() / "tiles");
  expect_same_fusion(out);
  expect_textures_kept(out);
}

// 1.0 (b3dm), 1.1 (glb, meshopt-compressed) and Draco contents, in the reference's frame.
TEST(TileFormats, Tiles3dGivesTheSameBuildings) {
  for (const std::string variant : {"b3dm", "meshopt", "draco"}) {
    SCOPED_TRACE(variant);
    expect_same_buildings(job_on("buildings_6_3dtiles_" + variant + "_split", "split",
                                 tiles3d_sets() / variant / "tileset.json", kReferenceFrame));
  }
}

TEST(TileFormats, Tiles3dGivesTheSameFusionResults) {
  for (const std::string variant : {"b3dm", "meshopt"}) {
    SCOPED_TRACE(variant);
    const fs::path out = job_on("buildings_6_3dtiles_" + variant + "_run", "run",
                                tiles3d_sets() / variant / "tileset.json", kReferenceFrame);
    expect_same_fusion(out);
    expect_textures_kept(out);
  }
}

// Without --srs the set's UTM zone (the reference's CRS here) and its centre, in whole
// metres, as origin: the same buildings.
TEST(TileFormats, Tiles3dWithoutSrsWorksInItsUtmZoneAroundItsCentre) {
  const fs::path out =
      job_on("buildings_6_3dtiles_utm_split", "split", tiles3d_sets() / "plain" / "tileset.json");
  const nlohmann::json report = nlohmann::json::parse(read_text(out / "split.json"));
  EXPECT_EQ(report["inputs"]["srs"], "EPSG:32650");
  const std::vector<double> origin = report["inputs"]["srs_origin"];
  ASSERT_EQ(origin.size(), 3u);
  for (int k = 0; k < 2; ++k)
    EXPECT_EQ(origin[k], std::round(origin[k]));
  EXPECT_EQ(origin[2], 0.0);
  EXPECT_NE(origin[0], 512000.0);  // the set's centre, not the reference's origin
  expect_same_buildings(out);
}

// `info` of each: its format, and the same tiles' faces.
TEST(TileFormats, InfoDescribesEachFormatWithTheSameFaces) {
  std::map<std::string, nlohmann::json> info;
  for (const auto& [name, path] : std::vector<std::pair<std::string, fs::path>>{
           {"OBJ", reference().district / "tiles"},
           {"OSGB", osgb_tiles() / "tiles"},
           {"3D Tiles", tiles3d_sets() / "b3dm" / "tileset.json"}}) {
    const testing::CommandResult r = run_semanticmesh({"info", path.string(), "--json"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    info[name] = nlohmann::json::parse(r.out);
    EXPECT_EQ(info[name]["format"], name);
  }
  EXPECT_EQ(info["OSGB"]["faces"], info["OBJ"]["faces"]);
  EXPECT_EQ(info["3D Tiles"]["faces"], info["OBJ"]["faces"]);
  EXPECT_EQ(info["OSGB"]["tiles"].size(), info["OBJ"]["tiles"].size());
  EXPECT_EQ(info["3D Tiles"]["tiles"].size(), info["OBJ"]["tiles"].size());
  EXPECT_EQ(info["OSGB"]["levels"], nlohmann::json::array({16, 17}));
  EXPECT_EQ(info["OBJ"]["levels"], nlohmann::json::array());
  EXPECT_EQ(info["3D Tiles"]["version"], "1.0");
  EXPECT_EQ(info["3D Tiles"]["frame"]["srs"], "EPSG:32650");
}

// --geometric-error picks the tree's cut; the options of one format given to another are
// refused, naming the one to use.
TEST(TileFormats, GeometricErrorChoosesTheLevelAndOptionsBelongToTheirFormat) {
  const fs::path lod = tiles3d_sets() / "lod" / "tileset.json";
  std::map<std::string, nlohmann::json> info;
  for (const std::string e : {"-1", "8", "100"}) {
    const testing::CommandResult r =
        run_semanticmesh({"info", lod.string(), "--json", "--geometric-error", e});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    info[e] = nlohmann::json::parse(r.out);
  }
  EXPECT_EQ(info["-1"]["tiles"][0]["name"], "fine.glb");  // the finest
  EXPECT_EQ(info["8"]["tiles"][0]["name"], "coarse.glb");
  EXPECT_EQ(info["100"]["tiles"][0]["name"], "coarse.glb");
  EXPECT_LT(info["8"]["faces"].get<size_t>(), info["-1"]["faces"].get<size_t>());
  EXPECT_EQ(info["-1"]["geometric_errors"], nlohmann::json::array({8, 0}));

  const fs::path& d = reference().district;
  const std::vector<std::pair<std::vector<std::string>, std::string>> refused = {
      {{"--tiles", lod.string(), "--lod", "16"}, "--lod is for ContextCapture tile sets"},
      {{"--tiles", (d / "tiles").string(), "--geometric-error", "4"},
       "--geometric-error is for 3D Tiles"},
      {{"--tiles", (d / "tiles").string(), "--srs", "EPSG:32650"}, "--srs and --origin are for"}};
  for (const auto& [tiles, says] : refused) {
    std::vector<std::string> args = {"split", "--footprints", (d / "footprints.gpkg").string(),
                                     "--out", "/nonexistent/out"};
    args.insert(args.end(), tiles.begin(), tiles.end());
    const testing::CommandResult r = run_semanticmesh(args);
    EXPECT_EQ(r.exit_code, 1) << tiles[1];
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace semanticmesh
