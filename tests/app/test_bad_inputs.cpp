// The corpus tests/bad_inputs/ through the command line (issue 11): for every broken file
// the documented behaviour - the exit code, a message naming the file and line, and the
// reason - and never a signal.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test_support.hpp"

namespace semanticmesh {
namespace {

struct Case {
  const char* file;               // under tests/bad_inputs/
  int exit_code;                  // 0: read (warnings or counts say what is wrong), 1: input error
  std::vector<std::string> says;  // each must appear in stdout or stderr
};

const std::string kCorpus = std::string(SEMANTICMESH_SOURCE_DIR) + "/tests/bad_inputs/";

const Case kCases[] = {
    {"obj/truncated_mid_line.obj",
     1,
     {"truncated_mid_line.obj:5: error:", "the file ends in the middle of this line"}},
    {"obj/index_out_of_range.obj",
     1,
     {"index_out_of_range.obj:4: error:", "vertex index 4 is out of range"}},
    {"obj/index_zero.obj", 1, {"index_zero.obj:4: error:", "vertex index 0 is invalid"}},
    {"obj/nan_inf_coordinates.obj",
     1,
     {"nan_inf_coordinates.obj:2: error: vertex 2 has a non-finite coordinate",
      "nan_inf_coordinates.obj:3: error: vertex 3 has a non-finite coordinate"}},
    {"obj/repeated_vertices.obj", 0, {"degenerate faces         1"}},
    {"obj/non_manifold_edge.obj", 0, {"non-manifold edges       1"}},
    {"obj/duplicate_faces.obj", 0, {"duplicate faces          1"}},
    {"obj/zero_area_face.obj", 0, {"zero-area faces          1"}},
    {"obj/missing_mtl.obj",
     0,
     {"missing_mtl.obj:1: warning: material library 'missing.mtl' not found",
      "missing_mtl.obj:5: warning: material 'wall' is not defined"}},
    {"obj/missing_texture.obj",
     0,
     {"missing_texture.mtl:2: warning: texture 'missing_texture.jpg' of material 'wall' not "
      "found"}},
    // \r\n, \n and a lone \r: four vertices and two faces, nothing lost.
    {"obj/mixed_line_endings.obj", 0, {"vertices                 4", "faces                    2"}},
    {"obj/utf8_bom.obj", 0, {"vertices                 3", "faces                    1"}},
    {"obj/empty.obj", 1, {"empty.obj: error: the file is empty (0 bytes)"}},
    {"ply/wrong_header.ply",
     1,
     {"wrong_header.ply:3: error: the vertex element has no property z"}},
    {"ply/short_body.ply",
     1,
     {"short_body.ply: error: the body does not match the header",
      "declares 3 vertices and 2 faces; read 3 and 1"}},
};

TEST(BadInputs, InfoSaysWhatIsWrongWithEveryFileOfTheCorpus) {
  for (const Case& c : kCases) {
    const testing::CommandResult r =
        testing::run_semanticmesh({"info", "--check", kCorpus + c.file});
    EXPECT_EQ(r.exit_code, c.exit_code) << c.file << "\n" << r.err;
    for (const std::string& s : c.says) {
      EXPECT_NE((r.out + r.err).find(s), std::string::npos)
          << c.file << ": expected \"" << s << "\" in\n"
          << r.out << r.err;
    }
  }
}

// convert refuses what it cannot read and leaves no output behind.
TEST(BadInputs, ConvertOfAnUnreadableFileWritesNothing) {
  testing::TempDir dir;
  for (const char* file : {"obj/truncated_mid_line.obj", "obj/index_zero.obj", "obj/empty.obj",
                           "ply/wrong_header.ply", "ply/short_body.ply"}) {
    const auto out = dir / "out.obj";
    const testing::CommandResult r =
        testing::run_semanticmesh({"convert", kCorpus + file, out.string()});
    EXPECT_EQ(r.exit_code, 1) << file << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << file;
    EXPECT_NE(r.err.find(std::string(file).substr(4)), std::string::npos) << file << r.err;
  }
}

}  // namespace
}  // namespace semanticmesh
