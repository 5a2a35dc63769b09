// `semanticmesh compare` on the command line: a small building of a synthetic district by
// every method, and the usage errors.

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <sstream>

#include "semanticmesh/core/text.hpp"
#include "semanticmesh/synth/district.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

namespace fs = std::filesystem;
using testing::run_semanticmesh;

// CSV rows as column name -> value (no quoted commas in the columns read here).
std::vector<std::map<std::string, std::string>> read_csv(const fs::path& path) {
  std::istringstream in(testing::read_text(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::string_view h : split(line, ","))
    header.emplace_back(h);
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::map<std::string, std::string> row;
    size_t k = 0;
    for (std::string_view v : split(line, ",")) {
      if (k < header.size()) row[header[k++]] = std::string(v);
    }
    rows.push_back(row);
  }
  return rows;
}

struct District {
  testing::TempDir dir;
  std::string building = "b0001";
  fs::path placements;
  District() {
    synth::SynthOptions o;
    o.buildings = 2;
    o.seed = 35;
    EXPECT_TRUE(synth::write_district(dir / "d", o).ok());
    // The first six placements of the building: the test stays fast.
    std::istringstream in(testing::read_text(dir / "d/placements.geojson"));
    std::string line, head, features;
    std::getline(in, head);
    int kept = 0;
    while (std::getline(in, line) && kept < 6) {
      if (line.find("\"building\":\"" + building + "\"") == std::string::npos) continue;
      if (line.back() == ',') line.pop_back();
      if (kept++ > 0) features += ",\n";
      features += line;
    }
    placements = dir / "six.geojson";
    testing::write_text(placements, head + "\n" + features + "\n]}\n");
  }
  std::vector<std::string> args(const std::string& out) const {
    const std::string d = (dir / "d").string();
    return {"compare",
            "--mesh",
            d + "/buildings/" + building + ".obj",
            "--placements",
            placements.string(),
            "--building",
            building,
            "--reference",
            d + "/reference/" + building + ".obj",
            "--out",
            out};
  }
};

TEST(CompareCli, WritesARowPerMethodWithCountsThatAddUp) {
  District d;
  const std::string out = (d.dir / "cmp").string();
  std::vector<std::string> args = d.args(out);
  for (const char* a : {"--methods", "ours,voxel,boolean,retriangulate,planar", "--voxel-sizes",
                        "0.2", "--snapshot", "b0001-window_0001"})
    args.emplace_back(a);
  const auto r = run_semanticmesh(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto rows = read_csv(fs::path(out) / "compare.csv");
  ASSERT_EQ(rows.size(), 5u);
  const std::vector<std::string> methods{"ours", "voxel 0.2 m", "boolean", "retriangulate",
                                         "planar"};
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    EXPECT_EQ(row.at("method"), methods[i]);
    EXPECT_EQ(row.at("building"), "b0001");
    const int placements = std::stoi(row.at("placements"));
    EXPECT_EQ(placements, 6);
    EXPECT_EQ(
        std::stoi(row.at("fused")) + std::stoi(row.at("rejected")) + std::stoi(row.at("failed")),
        placements)
        << methods[i];
    EXPECT_LE(std::stoi(row.at("intact")), std::stoi(row.at("fused"))) << methods[i];
    EXPECT_NEAR(std::stod(row.at("success_rate")), std::stoi(row.at("intact")) / 6.0, 1e-12);
    EXPECT_TRUE(fs::exists(fs::path(out) / "snapshots/b0001-window_0001" /
                           (i == 1 ? std::string("voxel_0.2.obj") : methods[i] + ".obj")))
        << methods[i];
  }
  // On a planar wall of few large triangles the method fuses the five windows intact
  // (the door, at the mesh's open bottom edge, fails validation: it would open a border
  // edge), within a few centimetres of the truth (pose noise ~2 cm and ~1.5 degrees), and
  // keeps the rest of the surface exactly; the voxels are coarser than the window's frame.
  EXPECT_GE(std::stoi(rows[0].at("intact")), 5);
  EXPECT_LT(std::stod(rows[0].at("beta_component_max")), 0.06);
  EXPECT_LT(std::stod(rows[0].at("beta_away")), 1e-9);
  EXPECT_GT(std::stod(rows[1].at("beta_component_max")), 0.1);
  EXPECT_NE(rows[2].at("note").find("close_holes"), std::string::npos);
  const auto components = read_csv(fs::path(out) / "components.csv");
  EXPECT_EQ(components.size(), 5u * 6u);
  // The last column, the kind of failure: "none" exactly where fused (the reason before it
  // may hold quoted commas, so it is read from the end of the line).
  std::istringstream lines(testing::read_text(fs::path(out) / "components.csv"));
  std::string line;
  std::getline(lines, line);
  EXPECT_TRUE(line.ends_with(",reason,failure")) << line;
  for (const auto& row : components) {
    std::getline(lines, line);
    const std::string failure = line.substr(line.rfind(',') + 1);
    EXPECT_EQ(failure == "none", row.at("status") == "fused") << line;
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / "compare.md"));
  EXPECT_NE(r.out.find("| ours | " + rows[0].at("intact") + " / 6 |"), std::string::npos) << r.out;
}

TEST(CompareCli, BadInputIsAUsageErrorNamingIt) {
  District d;
  const std::string out = (d.dir / "bad").string();
  std::vector<std::string> no_reference = d.args(out);
  no_reference.erase(no_reference.begin() + 7, no_reference.begin() + 9);  // --reference R
  auto r = run_semanticmesh(no_reference);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("--reference"), std::string::npos) << r.err;

  std::vector<std::string> unknown = d.args(out);
  unknown.insert(unknown.end(), {"--methods", "ours,marching-cubes"});
  r = run_semanticmesh(unknown);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("unknown method 'marching-cubes'"), std::string::npos) << r.err;

  std::vector<std::string> missing = d.args(out);
  missing[8] = (d.dir / "nowhere.obj").string();
  r = run_semanticmesh(missing);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nowhere.obj"), std::string::npos) << r.err;

  std::vector<std::string> sizes = d.args(out);
  sizes.insert(sizes.end(), {"--voxel-sizes", "0.1,-2"});
  r = run_semanticmesh(sizes);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("'-2'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace semanticmesh
