// The corpus tests/bad_inputs/ through the command line (issue 11): for every broken file
// the documented behaviour - the exit code, every diagnostic printed with its severity, the
// file and line it names and the reason - and never a signal.

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace semanticmesh {
namespace {

using testing::printed;

// A diagnostic the program must print: "<file>[:<line>]: <severity>: ...<says>...".
struct Said {
  Severity severity;
  const char* file;  // under tests/bad_inputs/
  int64_t line;      // 0: the file as a whole (empty, or a count that does not match)
  const char* says;
};

struct Case {
  const char* file;               // under tests/bad_inputs/
  int exit_code;                  // 0: read (warnings or counts say what is wrong), 1: input error
  std::vector<Said> diagnostics;  // all that is printed on stderr, in order
  std::vector<std::string> report;  // lines of the report on stdout (exit code 0)
};

constexpr Severity kError = Severity::Error;
constexpr Severity kWarning = Severity::Warning;

const std::string kCorpus = std::string(SEMANTICMESH_SOURCE_DIR) + "/tests/bad_inputs/";

const Case kCases[] = {
    {"obj/truncated_mid_line.obj",
     1,
     {{kError, "obj/truncated_mid_line.obj", 5,
       "face has 2 corners, expected at least 3 (the file ends in the middle of this line: cut "
       "short?)"}},
     {}},
    {"obj/index_out_of_range.obj",
     1,
     {{kError, "obj/index_out_of_range.obj", 4,
       "vertex index 4 is out of range (3 defined before this line)"}},
     {}},
    {"obj/index_zero.obj", 1, {{kError, "obj/index_zero.obj", 4, "vertex index 0 is invalid"}}, {}},
    {"obj/nan_inf_coordinates.obj",
     1,
     {{kError, "obj/nan_inf_coordinates.obj", 2, "vertex 2 has a non-finite coordinate"},
      {kError, "obj/nan_inf_coordinates.obj", 3, "vertex 3 has a non-finite coordinate"}},
     {}},
    {"obj/repeated_vertices.obj", 0, {}, {"degenerate faces         1"}},
    {"obj/non_manifold_edge.obj", 0, {}, {"non-manifold edges       1"}},
    {"obj/duplicate_faces.obj", 0, {}, {"duplicate faces          1"}},
    {"obj/zero_area_face.obj", 0, {}, {"zero-area faces          1"}},
    {"obj/missing_mtl.obj",
     0,
     {{kWarning, "obj/missing_mtl.obj", 1, "material library 'missing.mtl' not found"},
      {kWarning, "obj/missing_mtl.obj", 5, "material 'wall' is not defined"}},
     {}},
    {"obj/missing_texture.obj",
     0,
     {{kWarning, "obj/missing_texture.mtl", 2,
       "texture 'missing_texture.jpg' of material 'wall' not found"}},
     {}},
    // \r\n, \n and a lone \r: four vertices and two faces, nothing lost.
    {"obj/mixed_line_endings.obj",
     0,
     {},
     {"vertices                 4", "faces                    2"}},
    {"obj/utf8_bom.obj", 0, {}, {"vertices                 3", "faces                    1"}},
    {"obj/empty.obj", 1, {{kError, "obj/empty.obj", 0, "the file is empty (0 bytes)"}}, {}},
    {"ply/wrong_header.ply",
     1,
     {{kError, "ply/wrong_header.ply", 3, "the vertex element has no property z"}},
     {}},
    // Line 0: an ASCII body cut short is not given the line it ends on (io/src/ply_off.cpp).
    {"ply/short_body.ply",
     1,
     {{kError, "ply/short_body.ply", 0,
       "the body does not match the header (declares 3 vertices and 2 faces; read 3 and 1)"}},
     {}},
    // Tool-written 3D Tiles content (gltfpack, 3d-tiles-tools glbToB3dm), cut short.
    {"tiles3d/truncated.b3dm",
     1,
     {{kError, "tiles3d/truncated.b3dm", 0,
       "b3dm header says 696 bytes but the file has 100 (truncated; copy it again)"}},
     {}},
    {"tiles3d/truncated.glb",
     1,
     {{kError, "tiles3d/truncated.glb", 0,
       "truncated glTF: its header says 1232 bytes, only 400 are there"}},
     {}},
    // OSGB (written by osgconv; read through OpenSceneGraph's osgb plugin).
    {"osgb/truncated.osgb",
     1,
     {{kError, "osgb/truncated.osgb", 0,
       "not an OSGB file OpenSceneGraph can read: reading it failed (it ends before the scene "
       "does: cut short or corrupt)"}},
     {}},
    {"osgb/not_osgb.osgb",
     1,
     {{kError, "osgb/not_osgb.osgb", 0,
       "not an OSGB file OpenSceneGraph can read: it does not start with the osgb header"}},
     {}},
    // A PagedLOD naming a finer file that is not there: the tile is not read in part.
    {"osgb/missing_child.osgb",
     1,
     {{kError, "osgb/Tile_+000_+000_L17_0.osgb", 0,
       "osgb/missing_child.osgb; the tile is not read in part: restore the file from the "
       "delivery)"}},
     {}},
    {"osgb/triangle_and_line.osgb",
     0,
     {{kWarning, "osgb/triangle_and_line.osgb", 0,
       "1 primitive set(s) of points or lines were skipped: only surfaces are read"}},
     {"faces                    1"}},
};

size_t line_count(const std::string& text) {
  size_t n = 0;
  std::istringstream lines(text);
  for (std::string l; std::getline(lines, l);)
    ++n;
  return n;
}

// What the command printed about `c`: every diagnostic of the table, and nothing else on
// stderr.
void expect_diagnostics(const testing::CommandResult& r, const Case& c) {
  SCOPED_TRACE(c.file);
  for (const Said& s : c.diagnostics)
    EXPECT_TRUE(printed(r, s.severity, kCorpus + s.file, s.line, s.says));
  EXPECT_EQ(line_count(r.err), c.diagnostics.size()) << r.err;
}

TEST(BadInputs, InfoSaysWhatIsWrongWithEveryFileOfTheCorpus) {
  for (const Case& c : kCases) {
    const testing::CommandResult r =
        testing::run_semanticmesh({"info", "--check", kCorpus + c.file});
    EXPECT_EQ(r.exit_code, c.exit_code) << c.file << "\n" << r.err;
    expect_diagnostics(r, c);
    for (const std::string& s : c.report) {
      EXPECT_NE(r.out.find(s), std::string::npos) << c.file << ": expected \"" << s << "\" in\n"
                                                  << r.out;
    }
  }
}

// convert refuses what it cannot read, says the same as info, and leaves no output behind.
TEST(BadInputs, ConvertOfAnUnreadableFileWritesNothing) {
  testing::TempDir dir;
  for (const Case& c : kCases) {
    if (c.exit_code == 0) continue;
    const auto out = dir / "out.obj";
    const testing::CommandResult r =
        testing::run_semanticmesh({"convert", kCorpus + c.file, out.string()});
    EXPECT_EQ(r.exit_code, 1) << c.file << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << c.file;
    expect_diagnostics(r, c);
  }
}

}  // namespace
}  // namespace semanticmesh
