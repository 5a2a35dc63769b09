#include <gtest/gtest.h>

#include <utility>

#include "io_test_helpers.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/io/tileset_metadata.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using testing::each_is;
using testing::has_error;
using testing::has_warning;
using testing::TempDir;
using testing::write_text;

const LocalFrame kFrame{*parse_crs("EPSG:32650"), {512000, 3456000, 0}};
const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// A ContextCapture tile set under `dir`: metadata.xml and Data/ with the given files
// (paths relative to Data), each a one-triangle OBJ.
void make_tileset(const fs::path& dir, const std::vector<std::string>& data_files) {
  fs::create_directories(dir / "Data");
  ASSERT_TRUE(write_tileset_metadata(dir / "metadata.xml", kFrame).empty());
  for (const std::string& f : data_files) {
    fs::create_directories((dir / "Data" / f).parent_path());
    write_text(dir / "Data" / f, kTriangle);
  }
}

// Two tiles with levels 15 and 16, one with only its root, and things to ignore.
void make_district(const fs::path& dir) {
  make_tileset(dir, {
                        "Tile_-001_+000/Tile_-001_+000.obj",
                        "Tile_+001_+000/Tile_+001_+000.obj",
                        "Tile_+001_+000/Tile_+001_+000_L16_1.obj",
                        "Tile_+001_+000/Tile_+001_+000_L16_0.obj",
                        "Tile_+000_+000/Tile_+000_+000_L16_01.obj",
                        "Tile_+000_+000/Tile_+000_+000.obj",
                        "Tile_+000_+000/Tile_+000_+000_L15_0.obj",
                        "Tile_+000_+000/Tile_+000_+000_L16_00.obj",
                        "Tile_+000_+000/Tile_+000_+000_L160_0.obj",  // level 160, not 16
                        "Tile_+000_+000/other.obj",
                        "Tile_+000_+000/Tile_+000_+000.mtl",
                        "Other/Tile_x.obj",
                        "Tile_file.obj",  // a file, not a tile folder
                        "notes.txt",
                    });
}

// The problems of the tiles that have one, in tile order.
std::vector<std::string> problems(const TileSetLayout& layout) {
  std::vector<std::string> out;
  for (const TileFiles& t : layout.tiles) {
    if (!t.problem.empty()) out.push_back(t.problem);
  }
  return out;
}

// The tiles there is something to read of.
std::vector<std::string> tile_names(const TileSetLayout& layout) {
  std::vector<std::string> names;
  for (const TileFiles& t : layout.tiles) {
    if (t.problem.empty()) names.push_back(t.name);
  }
  return names;
}

TEST(TileSet, RootObjsOnlyByDefaultSortedByName) {
  TempDir dir;
  make_district(dir.path());
  const Result<TileSetLayout> r = read_tileset_layout(dir.path());
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  EXPECT_TRUE(r.diagnostics.empty());
  EXPECT_EQ(r->frame, kFrame);
  EXPECT_EQ(r->dir, dir.path());
  ASSERT_EQ(tile_names(*r),
            (std::vector<std::string>{"Tile_+000_+000", "Tile_+001_+000", "Tile_-001_+000"}));
  const fs::path data = dir / "Data";
  EXPECT_EQ(r->tiles[0].files,
            std::vector<fs::path>{data / "Tile_+000_+000" / "Tile_+000_+000.obj"});
  EXPECT_EQ(r->tiles[1].files,
            std::vector<fs::path>{data / "Tile_+001_+000" / "Tile_+001_+000.obj"});
  EXPECT_EQ(r->tiles[2].files,
            std::vector<fs::path>{data / "Tile_-001_+000" / "Tile_-001_+000.obj"});
}

TEST(TileSet, LodSelectsAllFilesOfThatLevelSortedAndSkipsTilesWithout) {
  TempDir dir;
  make_district(dir.path());
  const Result<TileSetLayout> r = read_tileset_layout(dir.path(), {.lod = 16});
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  const fs::path data = dir / "Data";
  ASSERT_EQ(tile_names(*r), (std::vector<std::string>{"Tile_+000_+000", "Tile_+001_+000"}));
  EXPECT_EQ(r->tiles[0].files, (std::vector<fs::path>{
                                   data / "Tile_+000_+000" / "Tile_+000_+000_L16_00.obj",
                                   data / "Tile_+000_+000" / "Tile_+000_+000_L16_01.obj",
                               }));
  EXPECT_EQ(r->tiles[1].files, (std::vector<fs::path>{
                                   data / "Tile_+001_+000" / "Tile_+001_+000_L16_0.obj",
                                   data / "Tile_+001_+000" / "Tile_+001_+000_L16_1.obj",
                               }));
  EXPECT_TRUE(r.diagnostics.empty());  // the tile without the level says why itself
  ASSERT_EQ(r->tiles.size(), 3u);
  EXPECT_EQ(r->tiles[2].name, "Tile_-001_+000");
  EXPECT_EQ(r->tiles[2].problem,
            "no files of level of detail 16 (Tile_-001_+000_L16_*.obj); the tile is skipped (it "
            "has no level-of-detail files)");

  const Result<TileSetLayout> l15 = read_tileset_layout(dir.path(), {.lod = 15});
  ASSERT_TRUE(l15.ok());
  ASSERT_EQ(tile_names(*l15), std::vector<std::string>{"Tile_+000_+000"});
  EXPECT_EQ(l15->tiles[0].files,
            std::vector<fs::path>{data / "Tile_+000_+000" / "Tile_+000_+000_L15_0.obj"});
  EXPECT_EQ(problems(*l15),
            (std::vector<std::string>{
                "no files of level of detail 15 (Tile_+001_+000_L15_*.obj); the tile is skipped "
                "(levels there: 16)",
                "no files of level of detail 15 (Tile_-001_+000_L15_*.obj); the tile is skipped "
                "(it has no level-of-detail files)"}));
}

// An OSGB set: each tile is its root file (its PagedLOD tree leads to the levels); a level
// asked for must have files in the folder. Other formats' files beside it do not count.
TEST(TileSet, OsgbTilesAreTheirRootFilesWhateverTheLevel) {
  TempDir dir;
  make_tileset(dir.path(),
               {"Tile_+000_+000/Tile_+000_+000.osgb", "Tile_+000_+000/Tile_+000_+000_L15_0.osgb",
                "Tile_+000_+000/Tile_+000_+000_L16_00.osgb", "Tile_+001_+000/Tile_+001_+000.osgb",
                "Tile_+001_+000/Tile_+001_+000_L15_0.osgb", "Tile_+002_+000/x.osgb",
                "Tile_+002_+000/Tile_+002_+000_L16_0.osgb"});
  const fs::path data = dir / "Data";
  const Result<TileSetLayout> r = read_tileset_layout(dir.path());
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.items().at(0));
  EXPECT_EQ(r->format, TileFormat::Osgb);
  EXPECT_EQ(r->lod, std::nullopt);
  ASSERT_EQ(tile_names(*r), (std::vector<std::string>{"Tile_+000_+000", "Tile_+001_+000"}));
  EXPECT_EQ(r->tiles[0].files,
            std::vector<fs::path>{data / "Tile_+000_+000" / "Tile_+000_+000.osgb"});
  EXPECT_EQ(problems(*r), std::vector<std::string>{
                              "no root OSGB Tile_+002_+000.osgb in this tile folder; the tile is "
                              "skipped (an OSGB tile's levels are reached from its root file)"});
  const Result<TileSetLayout> l16 = read_tileset_layout(dir.path(), {.lod = 16});
  ASSERT_TRUE(l16.ok());
  EXPECT_EQ(l16->lod, 16);
  ASSERT_EQ(tile_names(*l16), std::vector<std::string>{"Tile_+000_+000"});
  EXPECT_EQ(l16->tiles[0].files,
            std::vector<fs::path>{data / "Tile_+000_+000" / "Tile_+000_+000.osgb"});
  EXPECT_EQ(problems(*l16)[0],
            "no files of level of detail 16 (Tile_+001_+000_L16_*.osgb); the tile is skipped "
            "(levels there: 15)");
  // One OBJ tile makes it an OBJ set: the OSGB tiles are then tiles without their OBJ.
  write_text(data / "Tile_+001_+000" / "Tile_+001_+000.obj", kTriangle);
  const Result<TileSetLayout> mixed = read_tileset_layout(dir.path());
  ASSERT_TRUE(mixed.ok());
  EXPECT_EQ(mixed->format, TileFormat::Obj);
  EXPECT_EQ(tile_names(*mixed), std::vector<std::string>{"Tile_+001_+000"});
}

TEST(TileSet, TileWithoutRootObjIsKeptWithItsProblem) {
  TempDir dir;
  make_tileset(dir.path(),
               {"Tile_+000_+000/Tile_+000_+000.obj", "Tile_+001_+000/Tile_+001_+000_L15_0.obj",
                "Tile_+001_+000/Tile_+001_+000_L17_0.obj", "Tile_+002_+000/x.obj"});
  fs::create_directories(dir / "Data" / "Tile_+003_+000" / "Tile_+003_+000.obj");  // a folder
  const Result<TileSetLayout> r = read_tileset_layout(dir.path());
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(tile_names(*r), std::vector<std::string>{"Tile_+000_+000"});
  EXPECT_TRUE(r.diagnostics.empty());
  EXPECT_EQ(problems(*r),
            (std::vector<std::string>{
                "no root OBJ Tile_+001_+000.obj in this tile folder; the tile is skipped (it has "
                "levels of detail 15, 17: read one of those instead)",
                "no root OBJ Tile_+002_+000.obj in this tile folder; the tile is skipped (nor has "
                "it level-of-detail files)",
                "no root OBJ Tile_+003_+000.obj in this tile folder; the tile is skipped (nor has "
                "it level-of-detail files)"}));
  // The others stay in the layout, empty: their buildings are not whole.
  ASSERT_EQ(r->tiles.size(), 4u);
  for (size_t k = 1; k < 4; ++k)
    EXPECT_TRUE(r->tiles[k].files.empty());
  EXPECT_EQ(r->tiles[3].name, "Tile_+003_+000");
}

TEST(TileSet, NoUsableTileIsAnErrorThatKeepsTheWarnings) {
  TempDir dir;
  make_tileset(dir.path(), {"Tile_+000_+000/a.obj", "Tile_+001_+000/b.obj"});
  const Result<TileSetLayout> r = read_tileset_layout(dir.path());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.warning_count(), 2u);
  ASSERT_EQ(r.diagnostics.error_count(), 1u);
  EXPECT_EQ(r.diagnostics.items().back().file, (dir / "Data").string());
  EXPECT_EQ(r.diagnostics.items().back().message,
            "none of the 2 Tile_* folders has its root OBJ (see the warnings): no tile to read");
  // Each warning names its tile folder.
  for (const std::string tile : {"Tile_+000_+000", "Tile_+001_+000"}) {
    EXPECT_TRUE(has_warning(r.diagnostics, (dir / "Data" / tile).string(), 0,
                            "no root OBJ " + tile + ".obj in this tile folder"));
  }
  const Result<TileSetLayout> lod = read_tileset_layout(dir.path(), {.lod = 3});
  EXPECT_EQ(lod.diagnostics.error_count(), 1u);
  EXPECT_TRUE(has_error(lod.diagnostics, (dir / "Data").string(), 0,
                        "none of the 2 Tile_* folders has files of level of detail 3"));
  EXPECT_EQ(lod.diagnostics.items().back().message,
            "none of the 2 Tile_* folders has files of level of detail 3 (see the warnings): no "
            "tile to read");

  TempDir empty;
  make_tileset(empty.path(), {"notes.txt"});
  const Result<TileSetLayout> no_tile = read_tileset_layout(empty.path());
  EXPECT_TRUE(each_is(no_tile.diagnostics, Severity::Error, (empty / "Data").string(), 0));
  EXPECT_EQ(
      messages(no_tile.diagnostics),
      std::vector<std::string>{
          "no Tile_* folder: a ContextCapture tile set folder holds "
          "metadata.xml and Data/Tile_<x>_<y>/ with OBJ or OSGB tiles (one folder per tile)"});
}

// The only diagnostic of a failed read, an error on no line: file and message.
std::pair<std::string, std::string> only_error(const Result<TileSetLayout>& r) {
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.diagnostics.items().size(), 1u);
  if (r.diagnostics.empty()) return {};
  EXPECT_EQ(r.diagnostics.items()[0].severity, Severity::Error);
  EXPECT_EQ(r.diagnostics.items()[0].line, 0);
  return {r.diagnostics.items()[0].file, r.diagnostics.items()[0].message};
}

TEST(TileSet, MissingFolderMetadataOrDataAreErrors) {
  TempDir dir;
  EXPECT_EQ(only_error(read_tileset_layout(dir / "none")),
            std::make_pair((dir / "none").string(),
                           std::string("not found: expected a tile set folder (a ContextCapture "
                                       "tile set folder holds metadata.xml and Data/Tile_<x>_<y>/ "
                                       "with OBJ or OSGB tiles)")));
  write_text(dir / "mesh.obj", kTriangle);
  EXPECT_EQ(
      only_error(read_tileset_layout(dir / "mesh.obj")),
      std::make_pair(
          (dir / "mesh.obj").string(),
          std::string(
              "is not a folder: a ContextCapture tile set folder holds "
              "metadata.xml and Data/Tile_<x>_<y>/ with OBJ or OSGB tiles; to use one mesh file "
              "instead, give its frame with --srs and --origin")));
  fs::create_directories(dir / "Data" / "Tile_+000_+000");
  EXPECT_EQ(
      only_error(read_tileset_layout(dir.path())),
      std::make_pair(
          (dir / "metadata.xml").string(),
          std::string(
              "not found: a ContextCapture tile set folder holds "
              "metadata.xml and Data/Tile_<x>_<y>/ with OBJ or OSGB tiles; to use one mesh file "
              "instead, give its frame with --srs and --origin")));
  EXPECT_EQ(only_error(read_tileset_layout(dir.path(), {.lod = -1})),
            std::make_pair(dir.path().string(),
                           std::string("level of detail -1 is invalid: levels are numbers >= 0 "
                                       "(the n of Tile_*_L<n>_*.obj)")));

  TempDir no_data;
  ASSERT_TRUE(write_tileset_metadata(no_data / "metadata.xml", kFrame).empty());
  EXPECT_EQ(only_error(read_tileset_layout(no_data.path())),
            std::make_pair(
                (no_data / "Data").string(),
                std::string(
                    "not found: a ContextCapture tile set folder holds "
                    "metadata.xml and Data/Tile_<x>_<y>/ with OBJ or OSGB tiles (the tiles are in "
                    "Data)")));
  write_text(no_data / "Data", "");
  EXPECT_EQ(only_error(read_tileset_layout(no_data.path())),
            std::make_pair(
                (no_data / "Data").string(),
                std::string(
                    "is not a folder: a ContextCapture tile set folder holds "
                    "metadata.xml and Data/Tile_<x>_<y>/ with OBJ or OSGB tiles (the tiles are in "
                    "Data)")));
}

TEST(TileSet, MetadataErrorsPassThrough) {
  TempDir dir;
  make_tileset(dir.path(), {"Tile_+000_+000/Tile_+000_+000.obj"});
  write_text(dir / "metadata.xml", "<ModelMetadata>\n<SRS>UTM50</SRS>\n</ModelMetadata>\n");
  const Result<TileSetLayout> r = read_tileset_layout(dir.path());
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.items().size(), 1u);
  const Diagnostic& d = r.diagnostics.items()[0];
  EXPECT_EQ(d.severity, Severity::Error);
  EXPECT_EQ(d.file, (dir / "metadata.xml").string());
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.message,
            "unknown SRS 'UTM50': expected EPSG:<code>, ENU:<lat>,<lon> or a WKT definition");
}

TEST(TileSet, SingleMeshIsOneTileNamedAfterTheFile) {
  const TileSetLayout t = single_mesh_tileset("/data/b/house_12.obj", kFrame);
  EXPECT_EQ(t.frame, kFrame);
  EXPECT_EQ(t.dir, fs::path("/data/b"));
  ASSERT_EQ(t.tiles.size(), 1u);
  EXPECT_EQ(t.tiles[0].name, "house_12");
  EXPECT_EQ(t.tiles[0].files, std::vector<fs::path>{"/data/b/house_12.obj"});
}

TEST(ObjBounds, ExactOverVertexLinesOnly) {
  TempDir dir;
  // vt, vn, comments and faces hold larger numbers that must not count; CRLF, a BOM, a
  // 'w' value, a '+' sign, tabs and a last line without its end are all read as read_obj does.
  write_text(dir / "a.obj",
             "\xEF\xBB\xBF# SRS: EPSG:32650\r\n# v 1000 1000 1000\r\nmtllib none.mtl\r\n"
             "v 0.30000000000000004 -2.5 1e-300\r\n"
             "vt 99 99\r\nvn 0 0 50\r\n"
             "  v\t-0.0 +7 -3 1\r\n"
             "v 512345.123456789 3.25 -1e-300\r\n"
             "vp 1e9 1e9\r\nf 1 2 3\r\n"
             "v 1 2 3");
  const Result<Bounds> b = scan_obj_bounds(dir / "a.obj");
  ASSERT_TRUE(b.ok()) << format(b.diagnostics.items().at(0));
  EXPECT_TRUE(b.diagnostics.empty());
  EXPECT_FALSE(b->empty);
  EXPECT_EQ(b->min, (Vec3{-0.0, -2.5, -3}));
  EXPECT_EQ(b->max, (Vec3{512345.123456789, 7, 3}));

  // The same as the bounds of the mesh read in full, on a written file.
  MeshSoup grid = testing::grid_soup(7, 5);
  grid.positions[3] = {0.1 + 0.2, -1.0 / 3.0, 12.75};
  ASSERT_TRUE(write_obj(grid, dir / "grid.obj").empty());
  const Result<Bounds> g = scan_obj_bounds(dir / "grid.obj");
  ASSERT_TRUE(g.ok());
  const Bounds full = bounds(*read_obj(dir / "grid.obj"));
  EXPECT_EQ(g->min, full.min);
  EXPECT_EQ(g->max, full.max);
  EXPECT_EQ(g->min, (Vec3{0, -1.0 / 3.0, 0}));
  EXPECT_EQ(g->max, (Vec3{7, 5, 12.75}));
}

TEST(ObjBounds, BadVertexLineNamesFileAndLine) {
  struct Case {
    std::string text;
    int64_t line;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"v 0 0 0\n# x\nv 1 2\nv 1 x 3\n", 3, "vertex has 2 coordinates, expected 3"},
      {"v 0 0 0\r\nv 1 x 3\r\n", 2, "malformed number in vertex ('v x y z')"},
      {"v 0 0 0\nvt 0 0\nv 1 nan 3\n", 3, "vertex 2 has a non-finite coordinate (NaN or infinity)"},
  };
  TempDir dir;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    write_text(dir / "bad.obj", c.text);
    const Result<Bounds> r = scan_obj_bounds(dir / "bad.obj");
    ASSERT_FALSE(r.ok());
    ASSERT_EQ(r.diagnostics.items().size(), 1u);  // the first bad line ends the scan
    const Diagnostic& d = r.diagnostics.items()[0];
    EXPECT_EQ(d.severity, Severity::Error);
    EXPECT_EQ(d.file, (dir / "bad.obj").string());
    EXPECT_EQ(d.line, c.line);
    EXPECT_EQ(d.message, c.message);
    // read_obj says the same about that line.
    const Result<MeshSoup> full = read_obj(dir / "bad.obj");
    ASSERT_FALSE(full.ok());
    EXPECT_EQ(full.diagnostics.items().at(0).line, c.line);
    EXPECT_EQ(full.diagnostics.items().at(0).message, c.message);
    EXPECT_TRUE(has_error(full.diagnostics, d.file, c.line, c.message));
  }
}

// A file cut short in the middle of its last line (an unfinished copy): the scan and
// (when asked, as for a district's tiles) the read ignore the spoiled line, and the read
// says that the rest is missing.
TEST(ObjBounds, ACutShortLastLineIsIgnoredAndTheReadSaysGeometryIsMissing) {
  TempDir dir;
  write_text(dir / "cut.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nv 50 -3");
  const Result<Bounds> b = scan_obj_bounds(dir / "cut.obj");
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(b->max, (Vec3{1, 1, 0}));
  EXPECT_EQ(b->min, (Vec3{0, 0, 0}));
  const std::string cut = (dir / "cut.obj").string();
  const Result<MeshSoup> refused = read_obj(dir / "cut.obj");
  EXPECT_FALSE(refused.ok());  // by default, an error
  EXPECT_TRUE(has_error(refused.diagnostics, cut, 5,
                        "vertex has 2 coordinates, expected 3 (the file ends in the middle of "
                        "this line: cut short?)"));
  const Result<MeshSoup> m = read_obj(dir / "cut.obj", {.read_cut_short = true});
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->positions.size(), 3u);
  EXPECT_EQ(m->face_count(), 1u);
  ASSERT_EQ(m.diagnostics.items().size(), 1u);
  const Diagnostic& d = m.diagnostics.items()[0];
  EXPECT_EQ(d.severity, Severity::Warning);
  EXPECT_EQ(d.file, cut);
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.lost, Lost::Geometry);
  EXPECT_NE(d.message.find("cut short"), std::string::npos) << d.message;

  // A last line that parses is kept, with a warning that loses nothing: many exporters
  // omit the final newline, and a cut exactly after a line cannot be told from it.
  write_text(dir / "no_newline.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3");
  const Result<MeshSoup> kept = read_obj(dir / "no_newline.obj", {.read_cut_short = true});
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->face_count(), 1u);
  EXPECT_EQ(kept.diagnostics.worst_loss(), Lost::Nothing);
  EXPECT_TRUE(has_warning(kept.diagnostics, (dir / "no_newline.obj").string(), 4,
                          "the file does not end with a line end"));
  // Whole files lose nothing.
  write_text(dir / "whole.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(read_obj(dir / "whole.obj").diagnostics.worst_loss(), Lost::Nothing);
}

TEST(ObjBounds, NoVerticesOrNoFileIsAnError) {
  TempDir dir;
  write_text(dir / "none.obj", "# only a comment\nvt 0 0\nvn 0 0 1\n");
  const Result<Bounds> none = scan_obj_bounds(dir / "none.obj");
  EXPECT_TRUE(each_is(none.diagnostics, Severity::Error, (dir / "none.obj").string(), 0));
  EXPECT_EQ(messages(none.diagnostics),
            std::vector<std::string>{
                "has no vertices ('v x y z' lines): not an OBJ mesh, or an empty one"});
  write_text(dir / "empty.obj", "");
  const Result<Bounds> empty = scan_obj_bounds(dir / "empty.obj");
  EXPECT_TRUE(each_is(empty.diagnostics, Severity::Error, (dir / "empty.obj").string(), 0));
  EXPECT_EQ(messages(empty.diagnostics), std::vector<std::string>{"the file is empty (0 bytes)"});
  const Result<Bounds> missing = scan_obj_bounds(dir / "missing.obj");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.diagnostics.items().at(0).file, (dir / "missing.obj").string());
  EXPECT_TRUE(has_error(missing.diagnostics, (dir / "missing.obj").string(), 0,
                        "cannot open: No such file or directory"));
}

}  // namespace
}  // namespace semanticmesh::io
