// OSGB tiles read back against the OBJ tiles they were made of: a small OBJ tile set made
// here, turned into a ContextCapture-like OSGB tree by OpenSceneGraph's own osgconv
// (tests/support/make_osgb_tileset.sh), never by hand-made bytes.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "face_match.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/osgb.hpp"
#include "test_support.hpp"

namespace semanticmesh::io {
namespace {

namespace fs = std::filesystem;
using testing::has_error;
using testing::has_warning;
using testing::same_faces;
using testing::shell_quote;
using testing::TempDir;

const std::string kTile = "Tile_+000_+000";
constexpr int kCoarse = 16, kFinest = 17;  // make_osgb_tileset.sh --levels 2

// osgconv is a setup package (scripts/setup): its absence fails the tests, loudly.
bool have_osgconv() {
  static const bool found = testing::run_shell("command -v osgconv").exit_code == 0;
  return found;
}
#define REQUIRE_OSGCONV() \
  ASSERT_TRUE(have_osgconv()) << "osgconv not found: run scripts/setup (package openscenegraph)"

const std::string kOtherTile = "Tile_+001_+000";

// A rolling 40 x 30 grid of 2.5 m cells (2400 triangles), textured with an image whose
// top and bottom differ (a flip would show), offset by tile.
void write_obj_tile(const fs::path& data, const std::string& name, double x0) {
  const fs::path folder = data / name;
  fs::create_directories(folder);
  MeshSoup s = testing::grid_soup(40, 30, true);
  for (Vec3& p : s.positions) {
    p = {x0 + p[0] * 2.5, p[1] * 2.5, 0.0};
    p[2] = 3 * std::sin(p[0] / 7) * std::cos(p[1] / 5) + 0.01 * p[0];
  }
  s.materials[0].name = name;
  s.materials[0].diffuse.reset();
  s.materials[0].texture = name + ".jpg";
  s.materials[0].texture_path = folder / (name + ".jpg");
  ImageRgb image(128, 96);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      uint8_t* px = image.at(x, y);
      px[0] = static_cast<uint8_t>(2 * x);
      px[1] = static_cast<uint8_t>(y < 24 ? 230 : 2 * y);
      px[2] = static_cast<uint8_t>(((x / 16 + y / 16) % 2) ? 200 : 40);
    }
  }
  ASSERT_TRUE(write_jpeg(s.materials[0].texture_path, image, 90).empty());
  ASSERT_TRUE(write_obj(s, folder / (name + ".obj")).empty());
}

const fs::path& obj_tileset() {
  return testing::shared_output("osgb_obj_tileset", [](const fs::path& out) {
    testing::write_text(out / "metadata.xml",
                        "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n<ModelMetadata "
                        "version=\"1\">\n\t<SRS>EPSG:32650</SRS>\n\t<SRSOrigin>512000,3456000,"
                        "0</SRSOrigin>\n</ModelMetadata>\n");
    write_obj_tile(out / "Data", kTile, 0);
    write_obj_tile(out / "Data", kOtherTile, 100);
    return !::testing::Test::HasFailure();
  });
}

const fs::path& osgb_tileset() {
  return testing::shared_output("osgb_tileset", [](const fs::path& out) {
    const testing::CommandResult r = testing::run_shell(
        "bash " + shell_quote(SEMANTICMESH_SOURCE_DIR "/tests/support/make_osgb_tileset.sh") + " " +
        shell_quote(obj_tileset().string()) + " " + shell_quote(out.string()) + " --levels 2");
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.exit_code == 0;
  });
}

fs::path obj_tile(const std::string& tile = kTile) {
  return obj_tileset() / "Data" / tile / (tile + ".obj");
}
fs::path osgb_root(const std::string& tile = kTile) {
  return osgb_tileset() / "Data" / tile / (tile + ".osgb");
}

// osgconv with `args`, run in `dir`; its output on failure.
void osgconv(const fs::path& dir, const std::string& args) {
  const testing::CommandResult r = testing::run_shell("cd " + shell_quote(dir.string()) +
                                                      " && OSG_NOTIFY_LEVEL=FATAL osgconv " + args);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
}

std::string said(const Diagnostics& d) {
  std::string s;
  for (const Diagnostic& x : d)
    s += format(x) + "\n";
  return s;
}

Result<ImageRgb> decode(const std::string& bytes) {
  TempDir dir;
  testing::write_text(dir / "t.jpg", bytes);
  return read_image(dir / "t.jpg");
}

double mean_abs_difference(const ImageRgb& a, const ImageRgb& b) {
  double sum = 0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    sum += std::abs(int(a.pixels[i]) - int(b.pixels[i]));
  return sum / a.pixels.size();
}

TEST(Osgb, FinestLevelHasTheObjTilesFacesAndTexture) {
  REQUIRE_OSGCONV();
  for (const std::string& tile : {kTile, kOtherTile}) {
    SCOPED_TRACE(tile);
    const Result<MeshSoup> obj = read_obj(obj_tile(tile));
    ASSERT_TRUE(obj.ok());
    const Result<MeshSoup> osgb = read_osgb_tile(osgb_root(tile));
    ASSERT_TRUE(osgb.ok()) << said(osgb.diagnostics);
    EXPECT_TRUE(osgb.diagnostics.empty()) << said(osgb.diagnostics);
    EXPECT_EQ(check_invariants(*osgb), "");
    ASSERT_EQ(osgb->face_count(), obj->face_count());
    EXPECT_TRUE(same_faces(*obj, *osgb, 1e-3, 1e-6));

    // One material: the tile's texture, embedded, encoded again as JPEG.
    ASSERT_EQ(osgb->materials.size(), 1u);
    const Material& m = osgb->materials[0];
    EXPECT_EQ(m.name, tile);
    EXPECT_EQ(m.texture, tile + ".jpg");
    EXPECT_EQ(m.texture_path, osgb_root(tile).parent_path() / (tile + ".jpg"));
    EXPECT_FALSE(fs::exists(m.texture_path));
    ASSERT_TRUE(m.texture_bytes);
    EXPECT_EQ(image_bytes_problem(*m.texture_bytes), "");
    const Result<ImageRgb> got = decode(*m.texture_bytes);
    const Result<ImageRgb> want = read_image(obj_tile(tile).parent_path() / (tile + ".jpg"));
    ASSERT_TRUE(got.ok() && want.ok());
    ASSERT_EQ(got->width, want->width);
    ASSERT_EQ(got->height, want->height);
    // Not flipped (rows top first, as the file was) and within a JPEG generation.
    EXPECT_LT(mean_abs_difference(*got, *want), 2.0);
  }
}

// The pipeline reads tiles on several threads: the same soups as one at a time.
TEST(Osgb, ConcurrentReadsGiveTheSameSoups) {
  REQUIRE_OSGCONV();
  const MeshSoup one = *read_osgb_tile(osgb_root());
  const MeshSoup other = *read_osgb_tile(osgb_root(kOtherTile));
  std::vector<std::thread> threads;
  std::atomic<int> same{0};
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      const Result<MeshSoup> r = read_osgb_tile(osgb_root(t % 2 ? kOtherTile : kTile));
      same += r.ok() && *r == (t % 2 ? other : one);
    });
  }
  for (std::thread& t : threads)
    t.join();
  EXPECT_EQ(same, 4);
}

TEST(Osgb, ReadingIsDeterministic) {
  REQUIRE_OSGCONV();
  const Result<MeshSoup> a = read_osgb_tile(osgb_root());
  const Result<MeshSoup> b = read_osgb_tile(osgb_root());
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_TRUE(*a == *b);
  EXPECT_EQ(*a->materials[0].texture_bytes, *b->materials[0].texture_bytes);
}

// The level's geometry as osgconv sees it: the PagedLODs' inline child 0 of the level's
// files (osgconv does not page their file children in), written as OBJ by OSG's writer.
MeshSoup level_through_osgconv(int level) {
  MeshSoup all;
  TempDir dir;
  for (int h = 0; h < 2; ++h) {
    const fs::path file = osgb_root().parent_path() / (kTile + "_L" + std::to_string(level) + "_" +
                                                       std::to_string(h) + ".osgb");
    osgconv(dir.path(), shell_quote(file.string()) + " h.obj");
    const Result<MeshSoup> part = read_obj(dir / "h.obj", {.load_materials = false});
    EXPECT_TRUE(part.ok());
    if (!part) continue;
    const int32_t base = static_cast<int32_t>(all.positions.size());
    all.positions.insert(all.positions.end(), part->positions.begin(), part->positions.end());
    for (const Tri& t : part->triangles)
      all.add_triangle({t[0] + base, t[1] + base, t[2] + base});
  }
  return all;
}

TEST(Osgb, ACoarserLevelGivesThatLevelsFaces) {
  REQUIRE_OSGCONV();
  const Result<MeshSoup> finest = read_osgb_tile(osgb_root());
  const Result<MeshSoup> coarse = read_osgb_tile(osgb_root(), {.lod = kCoarse});
  const Result<MeshSoup> finest_by_number = read_osgb_tile(osgb_root(), {.lod = kFinest});
  ASSERT_TRUE(finest.ok() && coarse.ok() && finest_by_number.ok());
  EXPECT_TRUE(coarse.diagnostics.empty());
  EXPECT_EQ(finest_by_number->face_count(), finest->face_count());
  EXPECT_LT(coarse->face_count(), finest->face_count() * 3 / 4);  // simplified by 0.5
  EXPECT_GT(coarse->face_count(), 0u);

  MeshSoup want = level_through_osgconv(kCoarse);
  ASSERT_EQ(coarse->face_count(), want.face_count());
  MeshSoup got = *coarse;  // positions only: the OBJ writer's texture coordinates aside
  got.texcoords.clear();
  std::fill(got.triangle_texcoords.begin(), got.triangle_texcoords.end(), Tri{kNone, kNone, kNone});
  EXPECT_TRUE(same_faces(want, got, 1e-3, 0));
}

TEST(Osgb, ABranchEndingCoarserStandsInWithAWarning) {
  REQUIRE_OSGCONV();
  TempDir dir;
  fs::copy(osgb_root().parent_path(), dir.path());
  // Branch 1 ends at level 16: its leaf (OSG's file) is level 16 and level 17 is gone.
  const fs::path leaf16 = dir / (kTile + "_L16_1.osgb");
  fs::copy_file(dir / (kTile + "_L17_1.osgb"), leaf16, fs::copy_options::overwrite_existing);
  fs::remove(dir / (kTile + "_L17_1.osgb"));
  const Result<MeshSoup> r = read_osgb_tile(dir / (kTile + ".osgb"), {.lod = kFinest});
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(has_warning(r.diagnostics, leaf16.string(), 0,
                          "this branch of the tree ends at level 16, coarser than the requested "
                          "level 17: its finest geometry stands in"));
  EXPECT_EQ(r->face_count(), read_osgb_tile(osgb_root())->face_count());
}

TEST(Osgb, AnAbsentLevelSaysWhichLevelsThereAre) {
  REQUIRE_OSGCONV();
  const Result<MeshSoup> r = read_osgb_tile(osgb_root(), {.lod = 15});
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(r.diagnostics, osgb_root().string(), 0,
                        "no file of this tile has level of detail 15 (_L15_ in its name); its "
                        "levels: 16, 17"));
  EXPECT_TRUE(has_error(read_osgb_tile(osgb_root(), {.lod = -1}).diagnostics, osgb_root().string(),
                        0, "level of detail -1 is invalid"));
}

// Child files are found from a relative root path too (OSG sets the PagedLODs' database
// path to the folder as given).
TEST(Osgb, ARelativeRootPathFindsItsChildren) {
  REQUIRE_OSGCONV();
  const size_t faces = read_osgb_tile(osgb_root())->face_count();
  const fs::path here = fs::current_path();
  fs::current_path(osgb_tileset());
  const Result<MeshSoup> r = read_osgb_tile(fs::path("Data") / kTile / (kTile + ".osgb"));
  fs::current_path(here);
  ASSERT_TRUE(r.ok()) << said(r.diagnostics);
  EXPECT_EQ(r->face_count(), faces);
}

TEST(Osgb, ScanBoxHoldsEveryVertexOfTheFinestLevel) {
  REQUIRE_OSGCONV();
  for (const std::string& tile : {kTile, kOtherTile}) {
    const Result<OsgbTileSummary> scan = scan_osgb_tile(osgb_root(tile));
    ASSERT_TRUE(scan.ok());
    ASSERT_FALSE(scan->bounds.empty);
    const Result<MeshSoup> finest = read_osgb_tile(osgb_root(tile));
    ASSERT_TRUE(finest.ok());
    for (const Vec3& p : finest->positions) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(p[k], scan->bounds.min[k]) << tile;
        ASSERT_LE(p[k], scan->bounds.max[k]) << tile;
      }
    }
  }
}

TEST(Osgb, DescribeListsTheLevelsAndFiles) {
  REQUIRE_OSGCONV();
  const Result<OsgbTreeSummary> d = describe_osgb_tile(osgb_root());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->levels, (std::set<int>{16, 17}));
  ASSERT_EQ(d->files.size(), 5u);
  EXPECT_EQ(d->files[0], osgb_root());
  EXPECT_EQ(d->files[1].filename(), kTile + "_L16_0.osgb");
  EXPECT_EQ(d->files[2].filename(), kTile + "_L17_0.osgb");
  EXPECT_EQ(d->faces, read_obj(obj_tile())->face_count());
  EXPECT_EQ(d->textures, 1u);
  const Result<OsgbTreeSummary> coarse = describe_osgb_tile(osgb_root(), {.lod = kCoarse});
  ASSERT_TRUE(coarse.ok());
  EXPECT_EQ(coarse->levels, (std::set<int>{16, 17}));  // finer files read for their levels
  EXPECT_EQ(coarse->faces, read_osgb_tile(osgb_root(), {.lod = kCoarse})->face_count());
  const Bounds b = bounds(*read_osgb_tile(osgb_root()));
  EXPECT_EQ(d->bounds.min, b.min);
  EXPECT_EQ(d->bounds.max, b.max);
}

// `info` and `fuse` read a single tile root through read_mesh.
TEST(Osgb, ReadMeshReadsAnOsgbRootToItsFinestLevel) {
  REQUIRE_OSGCONV();
  EXPECT_EQ(format_of("a/T.OSGB"), MeshFormat::Osgb);
  const Result<MeshSoup> r = read_mesh(osgb_root());
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(*r == *read_osgb_tile(osgb_root()));
}

TEST(Osgb, LevelNumbersComeFromTheFileNames) {
  EXPECT_EQ(osgb_level_of("Tile_+000_+000_L16_0.osgb"), 16);
  EXPECT_EQ(osgb_level_of("Tile_-001_+002_L21_00130.osgb"), 21);
  EXPECT_EQ(osgb_level_of("Tile_+000_+000.osgb"), std::nullopt);
  EXPECT_EQ(osgb_level_of("Tile_+000_+000_L.osgb"), std::nullopt);
  EXPECT_EQ(osgb_level_of("Tile_+000_+000_L16.osgb"), std::nullopt);
}

// The other ways OSG stores an image: its file's name only (the texture stays that file)
// and its decoded pixels (encoded again, as an embedded file is).
TEST(Osgb, ReferencedAndRawImages) {
  REQUIRE_OSGCONV();
  TempDir dir;
  for (const char* ext : {".obj", ".mtl", ".jpg"})
    fs::copy_file(obj_tile().replace_extension(ext), dir / (kTile + ext));
  const std::string obj = kTile + ".obj";
  osgconv(dir.path(), "-O 'noRotation WriteImageHint=UseExternal' " + obj + " external.osgb");
  osgconv(dir.path(), "-O 'noRotation WriteImageHint=IncludeData' " + obj + " raw.osgb");
  const Result<MeshSoup> external = read_osgb_tile(dir / "external.osgb");
  ASSERT_TRUE(external.ok());
  ASSERT_EQ(external->materials.size(), 1u);
  EXPECT_EQ(external->materials[0].texture_path, dir / (kTile + ".jpg"));
  EXPECT_EQ(external->materials[0].texture, kTile + ".jpg");
  EXPECT_FALSE(external->materials[0].texture_bytes);

  // Looked for beside the file only (not in the current folder): gone, the faces stay.
  fs::copy_file(dir / "external.osgb", dir / "elsewhere.osgb");
  fs::create_directory(dir / "sub");
  fs::rename(dir / "elsewhere.osgb", dir / "sub" / "external.osgb");
  const fs::path here = fs::current_path();
  fs::current_path(dir.path());  // where the texture is
  const Result<MeshSoup> lost = read_osgb_tile(dir / "sub" / "external.osgb");
  fs::current_path(here);
  ASSERT_TRUE(lost.ok());
  EXPECT_TRUE(has_warning(lost.diagnostics, (dir / "sub" / "external.osgb").string(), 0,
                          "texture '" + kTile + ".jpg' cannot be read"));
  EXPECT_EQ(lost.diagnostics.worst_loss(), Lost::Appearance);
  EXPECT_TRUE(lost->materials.empty());
  EXPECT_EQ(lost->face_count(), external->face_count());

  const Result<MeshSoup> raw = read_osgb_tile(dir / "raw.osgb");
  ASSERT_TRUE(raw.ok());
  ASSERT_EQ(raw->materials.size(), 1u);
  ASSERT_TRUE(raw->materials[0].texture_bytes);
  const Result<ImageRgb> got = decode(*raw->materials[0].texture_bytes);
  const Result<ImageRgb> want = read_image(dir / (kTile + ".jpg"));
  ASSERT_TRUE(got.ok() && want.ok());
  EXPECT_LT(mean_abs_difference(*got, *want), 2.0);
  EXPECT_EQ(raw->face_count(), external->face_count());
}

// --- Broken files: each a clear error naming the file, no crash -------------------------

std::string bytes_of(const fs::path& p) {
  return testing::read_text(p);
}

TEST(Osgb, BrokenFilesAreErrorsNamingTheFile) {
  REQUIRE_OSGCONV();
  TempDir dir;
  const std::string leaf = bytes_of(osgb_root().parent_path() / (kTile + "_L17_0.osgb"));
  struct Case {
    std::string name, bytes, says;
  };
  std::mt19937 rng(7);
  std::string random(4096, '\0');
  for (char& c : random)
    c = static_cast<char>(rng());
  const Case cases[] = {
      {"empty.osgb", "", "the file is empty (0 bytes)"},
      {"random.osgb", random, "not an OSGB file OpenSceneGraph can read: it does not start with"},
      {"truncated.osgb", leaf.substr(0, leaf.size() / 2),
       "not an OSGB file OpenSceneGraph can read"},
      {"header_only.osgb", leaf.substr(0, 40), "not an OSGB file OpenSceneGraph can read"},
      {"text.osgb", "#Ascii Scene \n", "it does not start with the osgb header"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    testing::write_text(dir / c.name, c.bytes);
    const Result<MeshSoup> r = read_osgb_tile(dir / c.name);
    EXPECT_FALSE(r.ok());
    EXPECT_TRUE(has_error(r.diagnostics, (dir / c.name).string(), 0, c.says));
    EXPECT_FALSE(scan_osgb_tile(dir / c.name).ok());
    EXPECT_FALSE(describe_osgb_tile(dir / c.name).ok());
  }
  EXPECT_TRUE(has_error(read_osgb_tile(dir / "none.osgb").diagnostics, (dir / "none.osgb").string(),
                        0, "no such file"));
}

// Corrupt files the fuzzer found: OSG's plugin crashes on the first (a null primitive set)
// and would loop on the second for ever; both are errors naming the file.
TEST(Osgb, FilesOsgCrashOrLoopsOnAreErrors) {
  const fs::path found = SEMANTICMESH_SOURCE_DIR "/tests/fuzz/regressions/osgb";
  const Result<MeshSoup> crash = read_osgb_tile(found / "null_primitive_set_crashes_osg.osgb");
  EXPECT_TRUE(has_error(crash.diagnostics, (found / "null_primitive_set_crashes_osg.osgb").string(),
                        0,
                        "not an OSGB file OpenSceneGraph can read: its osgb plugin crashes on it "
                        "(Segmentation fault; in a trial process)"));
  const fs::path loop = found / "corrupt_count_loops_on_failed_stream.osgb";
  EXPECT_TRUE(has_error(read_osgb_tile(loop).diagnostics, loop.string(), 0,
                        "not an OSGB file OpenSceneGraph can read: reading it failed (it ends "
                        "before the scene does: cut short or corrupt)"));
}

// A corrupt string length (2 GiB) in an otherwise good file: OSG would allocate it. The
// worker's memory cap makes that an error about the file, not this process's memory.
TEST(Osgb, AFileOsgWouldAllocateGigabytesForIsAnError) {
  REQUIRE_OSGCONV();
  TempDir dir;
  std::string bytes = bytes_of(osgb_root().parent_path() / (kTile + "_L17_0.osgb"));
  const size_t at = bytes.find("osg::Geometry");
  ASSERT_NE(at, std::string::npos);
  uint32_t length = 0;
  std::memcpy(&length, bytes.data() + at - 4, 4);
  ASSERT_EQ(length, 13u);  // the class name's length, just before it
  length = 0x7ffffff0;
  std::memcpy(bytes.data() + at - 4, &length, 4);
  testing::write_text(dir / "huge_string.osgb", bytes);
#ifdef __SANITIZE_ADDRESS__  // AddressSanitizer's operator new aborts instead of throwing
  const std::string says = "its osgb plugin fails on it (the trial process exited with";
#else
  const std::string says =
      "its osgb plugin would need more than 64 times the file's size in memory (in a trial "
      "process)";
#endif
  EXPECT_TRUE(has_error(read_osgb_tile(dir / "huge_string.osgb").diagnostics,
                        (dir / "huge_string.osgb").string(), 0, says));
  // The worker that refused it reads the next file.
  EXPECT_TRUE(read_osgb_tile(osgb_root()).ok());
}

// The trials run in worker processes (io/src/osg_trial.hpp): a file that crashes OSG costs
// its worker only, on any thread, while other threads allocate (a fork of this threaded
// process could wait for ever on an allocator lock one of them held); a crash in a worker
// that had read good files before is told apart from what those files did to it.
TEST(Osgb, FilesThatCrashOsgAmongGoodOnesOnManyThreadsCostOnlyThemselves) {
  REQUIRE_OSGCONV();
  const fs::path crash = fs::path(SEMANTICMESH_SOURCE_DIR "/tests/fuzz/regressions/osgb") /
                         "null_primitive_set_crashes_osg.osgb";
  const MeshSoup one = *read_osgb_tile(osgb_root());
  std::atomic<bool> reading{true};
  std::vector<std::thread> allocators;
  for (int t = 0; t < 2; ++t) {
    allocators.emplace_back([&, t] {
      std::mt19937 rng(t);
      std::vector<std::vector<char>> held(64);
      while (reading)
        held[rng() % held.size()].assign(rng() % 100000, 'x');
    });
  }
  std::atomic<int> good{0}, crashed{0};
  std::vector<std::thread> readers;
  for (int t = 0; t < 4; ++t) {
    readers.emplace_back([&, t] {
      for (int i = 0; i < 6; ++i) {
        if ((i + t) % 3 == 2) {
          crashed += has_error(read_osgb_tile(crash).diagnostics, crash.string(), 0,
                               "its osgb plugin crashes on it (Segmentation fault; in a trial "
                               "process)");
        } else {
          const Result<MeshSoup> r = read_osgb_tile(osgb_root());
          good += r.ok() && *r == one && r.diagnostics.empty();
        }
      }
    });
  }
  for (std::thread& t : readers)
    t.join();
  reading = false;
  for (std::thread& t : allocators)
    t.join();
  EXPECT_EQ(good, 16);
  EXPECT_EQ(crashed, 8);
}

// This process's trial workers (argv[0] "semanticmesh-osgb-trial"), by pid.
std::vector<int> trial_workers() {
  std::vector<int> pids;
  for (const fs::directory_entry& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = testing::read_text(e.path() / "stat");
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream fields(stat.substr(close + 2));
    char state;
    int parent = 0;
    fields >> state >> parent;
    const std::string command = testing::read_text(e.path() / "cmdline");
    if (parent == getpid() && command.c_str() == std::string("semanticmesh-osgb-trial"))
      pids.push_back(std::stoi(name));
  }
  return pids;
}

TEST(Osgb, ATrialWorkerThatDiesIdleIsReplaced) {
  REQUIRE_OSGCONV();
  const MeshSoup one = *read_osgb_tile(osgb_root());
  const std::vector<int> workers = trial_workers();
  ASSERT_FALSE(workers.empty());
  for (const int pid : workers)
    kill(pid, SIGKILL);
  const Result<MeshSoup> again = read_osgb_tile(osgb_root());
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, one);
  EXPECT_TRUE(again.diagnostics.empty());  // not read without a trial
  const std::vector<int> now = trial_workers();
  ASSERT_FALSE(now.empty());
  for (const int pid : now)
    EXPECT_EQ(std::count(workers.begin(), workers.end(), pid), 0);
}

TEST(Osgb, AMissingOrBrokenChildFailsTheWholeTile) {
  REQUIRE_OSGCONV();
  TempDir dir;
  fs::copy(osgb_root().parent_path(), dir.path());
  const fs::path root = dir / (kTile + ".osgb");
  const fs::path child = dir / (kTile + "_L17_1.osgb");
  const fs::path parent = dir / (kTile + "_L16_1.osgb");
  fs::remove(child);
  Result<MeshSoup> r = read_osgb_tile(root);
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(has_error(
      r.diagnostics, child.string(), 0,
      "no such file (a child file named by " + parent.string() + "; the tile is not read in part"));
  EXPECT_FALSE(describe_osgb_tile(root).ok());
  EXPECT_TRUE(scan_osgb_tile(root).ok());  // the root alone is fine
  // Not needed at the coarser level: read without it.
  EXPECT_TRUE(read_osgb_tile(root, {.lod = kCoarse}).ok());

  testing::write_text(child, "not osgb");
  r = read_osgb_tile(root);
  EXPECT_TRUE(
      has_error(r.diagnostics, child.string(), 0, "not an OSGB file OpenSceneGraph can read"));
}

}  // namespace
}  // namespace semanticmesh::io
