// The synthetic district: deterministic bytes, readable by our own readers, exact truth.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "semanticmesh/core/geometry.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/io/tileset_metadata.hpp"
#include "semanticmesh/synth/district.hpp"
#include "test_support.hpp"

namespace semanticmesh::synth {
namespace {

namespace fs = std::filesystem;
using testing::has_error;
using testing::TempDir;

SynthOptions small(int buildings = 12) {
  SynthOptions o;
  o.buildings = buildings;
  o.seed = 7;
  o.bad_placements = 0.1;
  return o;
}

// One district for the read-only tests, made once per ctest run (testing::shared_output).
const fs::path& district() {
  return testing::shared_output("synth_small",
                                [](const fs::path& d) { return write_district(d, small()).ok(); });
}

std::map<std::string, std::string> all_files(const fs::path& root) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.is_regular_file())
      files[fs::relative(e.path(), root).string()] = testing::read_text(e.path());
  }
  return files;
}

// The district written with one thread and with two, as file name -> bytes.
std::map<std::string, std::string> same_bytes_for_one_and_two_threads(const fs::path& dir,
                                                                      SynthOptions o) {
  o.threads = 1;
  EXPECT_TRUE(write_district(dir / "a", o).ok());
  o.threads = 2;
  EXPECT_TRUE(write_district(dir / "b", o).ok());
  const auto a = all_files(dir / "a"), b = all_files(dir / "b");
  EXPECT_EQ(a.size(), b.size());
  for (const auto& [name, bytes] : a) {
    EXPECT_TRUE(b.count(name) && bytes == b.at(name)) << name << " differs";
  }
  return a;
}

TEST(Synth, SameOptionsGiveTheSameBytesForAnyThreadCount) {
  TempDir dir;
  const auto a = same_bytes_for_one_and_two_threads(dir.path(), small(9));
  EXPECT_GT(a.size(), 9u * 5);  // obj, mtl, jpg per building, reference, tiles, ...
  SynthOptions other = small(9);
  other.seed = 8;
  ASSERT_TRUE(write_district(dir / "c", other).ok());
  EXPECT_NE(a.at("placements.geojson"), all_files(dir / "c").at("placements.geojson"));
}

TEST(Synth, PhotogrammetricFacadesGiveTheSameBytesForAnyThreadCount) {
  TempDir dir;
  SynthOptions o = small(2);
  o.seed = 13;  // a cylinder and an L-shape of 2 floors: arcs and straight walls, kept small
  o.facade_kinds = {FacadeKind::Photogrammetric};
  const auto a = same_bytes_for_one_and_two_threads(dir.path(), o);
  EXPECT_GT(a.size(), 2u * 5);
  EXPECT_NE(a.at("summary.json").find("\"photogrammetric\""), std::string::npos);
}

TEST(Synth, WritesTheLayoutTheIssueNames) {
  const fs::path& d = district();
  for (const char* f : {"tiles/metadata.xml", "footprints.gpkg", "placements.geojson",
                        "summary.json", "components/manifest.json", "buildings/b0001.obj",
                        "buildings/b0001.jpg", "reference/b0012.obj"}) {
    EXPECT_TRUE(fs::exists(d / f)) << f;
  }
  size_t tiles = 0;
  for (const auto& e : fs::directory_iterator(d / "tiles/Data")) {
    const std::string name = e.path().filename().string();
    EXPECT_EQ(name.rfind("Tile_+", 0), 0u) << name;
    EXPECT_TRUE(fs::exists(e.path() / (name + ".obj")));
    EXPECT_TRUE(fs::exists(e.path() / (name + ".mtl")));
    EXPECT_TRUE(fs::exists(e.path() / (name + ".jpg")));
    ++tiles;
  }
  EXPECT_GE(tiles, 2u);
}

TEST(Synth, OurReadersReadEverythingItWrites) {
  const fs::path& d = district();
  Result<LocalFrame> frame = io::read_tileset_metadata(d / "tiles/metadata.xml");
  ASSERT_TRUE(frame.ok());
  EXPECT_EQ(to_string(frame->crs), "EPSG:32650");
  EXPECT_EQ(frame->origin, (Vec3{512000, 3456000, 0}));

  Result<FootprintSet> fp = io::read_footprints(d / "footprints.gpkg");
  ASSERT_TRUE(fp.ok());
  ASSERT_EQ(fp->footprints.size(), 12u);
  EXPECT_EQ(fp->footprints[0].id, "b0001");
  EXPECT_EQ(to_string(*fp->crs), "EPSG:32650");
  for (const Footprint& f : fp->footprints) {
    EXPECT_TRUE(f.facade_kind == "planar" || f.facade_kind == "curved" || f.facade_kind == "noisy")
        << f.id;
    EXPECT_GT(f.height, 5.0);
    ASSERT_EQ(f.polygons.size(), 1u);
    EXPECT_GT(signed_area(f.polygons[0].outer), 50.0);
  }

  Result<PlacementSet> pl = io::read_placements(d / "placements.geojson");
  ASSERT_TRUE(pl.ok());
  EXPECT_TRUE(pl.diagnostics.empty());
  EXPECT_GT(pl->placements.size(), 100u);
  size_t bad = 0;
  for (const Placement& p : pl->placements) {
    bad += p.expect == "reject";
    if (p.expect == "reject") {
      EXPECT_FALSE(p.reason.empty()) << p.id;
    }
  }
  EXPECT_NEAR(static_cast<double>(bad), 0.1 * static_cast<double>(pl->placements.size() - bad),
              12.0);

  Result<std::vector<Component>> lib = io::read_component_library(d / "components");
  ASSERT_TRUE(lib.ok());
  ASSERT_EQ(lib->size(), 4u);  // window, door, balcony, cornice
  for (const Component& c : *lib)
    EXPECT_EQ(border_loops(c.mesh).size(), 1u) << c.spec.name;

  for (const char* folder : {"buildings", "reference"}) {
    for (const auto& e : fs::directory_iterator(d / folder)) {
      if (e.path().extension() != ".obj") continue;
      Result<MeshSoup> m = io::read_obj(e.path());
      ASSERT_TRUE(m.ok()) << e.path();
      EXPECT_TRUE(m.diagnostics.empty()) << e.path() << ": " << format(m.diagnostics.items()[0]);
      ASSERT_TRUE(m->frame.has_value()) << e.path();
      const TopologyReport t = analyze_topology(*m);
      EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u)
          << e.path();
      EXPECT_EQ(t.components, 1u) << e.path();
    }
  }
}

TEST(Synth, GdalsOwnToolReadsTheGeoPackage) {
  if (std::system("command -v ogrinfo >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "ogrinfo is not installed";
  TempDir dir;  // not beside the district: it is shared, read only
  const std::string cmd = "ogrinfo -so -al '" + (district() / "footprints.gpkg").string() +
                          "' > '" + (dir / "ogrinfo.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string out = testing::read_text(dir / "ogrinfo.txt");
  EXPECT_NE(out.find("Feature Count: 12"), std::string::npos) << out;
  EXPECT_NE(out.find("facade_kind"), std::string::npos) << out;
}

double distance_to(const MeshSoup& m, const Vec3& p) {
  double best = 1e300;
  for (const Tri& t : m.triangles) {
    const Vec3 q =
        closest_point_on_triangle(p, m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]);
    best = std::min(best, distance(p, q));
  }
  return best;
}

TEST(Synth, EveryValidPlacementLiesOnItsBuildingsFacadeInTheReference) {
  const fs::path& d = district();
  Result<PlacementSet> pl = io::read_placements(d / "placements.geojson");
  ASSERT_TRUE(pl.ok());
  std::map<std::string, MeshSoup> refs;
  size_t checked = 0, off = 0;
  for (const Placement& p : pl->placements) {
    if (p.building != "b0001" && p.building != "b0004" && p.building != "b0005" &&
        p.building != "b0007")
      continue;
    if (!refs.count(p.building)) {
      Result<MeshSoup> m = io::read_obj(d / "reference" / (p.building + ".obj"));
      ASSERT_TRUE(m.ok());
      refs[p.building] = std::move(*m);
    }
    const MeshSoup& ref = refs[p.building];
    const Vec3 o = ref.frame->origin;
    // The rim's corners, from the written (noisy) pose.
    const Vec3 n = p.normal, u = p.up;
    const Vec3 r{u[1] * n[2] - u[2] * n[1], u[2] * n[0] - u[0] * n[2], u[0] * n[1] - u[1] * n[0]};
    double worst = 0;
    for (double sx : {-0.5, 0.5}) {
      for (double sy : {-0.5, 0.5}) {
        Vec3 q;
        for (int k = 0; k < 3; ++k)
          q[k] = p.centre[k] - o[k] + sx * p.width * r[k] + sy * p.height * u[k];
        worst = std::max(worst, distance_to(ref, q));
      }
    }
    if (p.expect == "fuse") {
      EXPECT_LT(worst, 0.15) << p.id;  // a few cm of pose noise, and the arc of curved walls
      bool has_group = false;
      for (const SemanticGroup& g : ref.groups)
        has_group = has_group || p.id == p.building + "-" + g.name;
      EXPECT_TRUE(has_group) << p.id << " has no group in the reference";
      ++checked;
    } else if (p.reason.rfind("off any facade", 0) == 0) {
      EXPECT_GT(worst, 1.0) << p.id;  // 6 m out; a courtyard's far wall may be nearer
      ++off;
    }
  }
  EXPECT_GT(checked, 50u);
  EXPECT_GT(off, 0u);
}

TEST(Synth, TilesAreCutAtTheirBorders) {
  const fs::path& d = district();
  size_t faces = 0;
  for (const auto& e : fs::directory_iterator(d / "tiles/Data")) {
    const std::string name = e.path().filename().string();  // Tile_+XXX_+YYY
    const int ix = std::stoi(name.substr(5, 4)), iy = std::stoi(name.substr(10, 4));
    Result<MeshSoup> m = io::read_obj(e.path() / (name + ".obj"));
    ASSERT_TRUE(m.ok());
    EXPECT_TRUE(m.diagnostics.empty()) << name;
    for (const Vec3& p : m->positions) {
      EXPECT_GE(p[0], ix * 100.0) << name;
      EXPECT_LE(p[0], ix * 100.0 + 100.0) << name;
      EXPECT_GE(p[1], iy * 100.0) << name;
      EXPECT_LE(p[1], iy * 100.0 + 100.0) << name;
    }
    for (const Tri& t : m->triangle_texcoords)
      EXPECT_NE(t[0], kNone);
    faces += m->face_count();
  }
  EXPECT_GT(faces, 10000u);
  const std::string summary = testing::read_text(d / "summary.json");
  EXPECT_EQ(summary.find("\"buildings_on_several_tiles\": 0"), std::string::npos);
}

// Mean and coefficient of variation of a mesh's edge lengths.
std::pair<double, double> edge_stats(const MeshSoup& m) {
  std::vector<double> len;
  for (const Tri& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Vec3 &a = m.positions[t[k]], &b = m.positions[t[(k + 1) % 3]];
      len.push_back(std::hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]));
    }
  }
  double mean = 0, var = 0;
  for (double l : len)
    mean += l;
  mean /= static_cast<double>(len.size());
  for (double l : len)
    var += (l - mean) * (l - mean);
  return {mean, std::sqrt(var / static_cast<double>(len.size())) / mean};
}

TEST(Synth, FacadeKindsDifferAndDensityIsNonUniform) {
  const fs::path& d = district();
  Result<FootprintSet> fp = io::read_footprints(d / "footprints.gpkg");
  ASSERT_TRUE(fp.ok());
  std::map<std::string, std::vector<double>> mean_edge;
  for (const Footprint& f : fp->footprints) {
    Result<MeshSoup> m = io::read_obj(d / "buildings" / (f.id + ".obj"));
    ASSERT_TRUE(m.ok());
    const auto [mean, cv] = edge_stats(*m);
    EXPECT_GT(cv, 0.3) << f.id << " (" << f.facade_kind << ") is too uniform";
    mean_edge[f.facade_kind].push_back(mean);
  }
  ASSERT_EQ(mean_edge.size(), 3u);  // all three kinds occur in 12 buildings with seed 7
  const auto avg = [](const std::vector<double>& v) {
    double s = 0;
    for (double x : v)
      s += x;
    return s / static_cast<double>(v.size());
  };
  // Planar façades have few large triangles; noisy ones are dense.
  EXPECT_GT(avg(mean_edge["planar"]), 1.5 * avg(mean_edge["noisy"]));
}

TEST(Synth, RejectsBadOptionsAndForeignFolders) {
  TempDir dir;
  SynthOptions o = small(2);
  o.tile_size = 1;
  // Options, not files: no file or line.
  const Result<SynthSummary> tile = write_district(dir / "x", o);
  EXPECT_FALSE(tile.ok());
  EXPECT_TRUE(
      has_error(tile.diagnostics, "", 0, "--tile-size must be between 10 and 10000 metres"));
  o = small(2);
  o.bad_placements = 2;
  const Result<SynthSummary> bad = write_district(dir / "x", o);
  EXPECT_FALSE(bad.ok());
  EXPECT_TRUE(has_error(bad.diagnostics, "", 0,
                        "--bad-placements is a fraction of the valid placements, between 0 and 1"));
  testing::write_text(dir / "precious.txt", "keep me");
  Result<SynthSummary> r = write_district(dir.path(), small(2));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.diagnostics.items()[0].message.find("not a synth output"), std::string::npos);
  EXPECT_TRUE(has_error(r.diagnostics, dir.path().string(), 0,
                        "the folder is not empty and is not a synth output"));
  EXPECT_TRUE(fs::exists(dir / "precious.txt"));
  // An earlier output is replaced whole: no tile of a larger district survives.
  ASSERT_TRUE(write_district(dir / "y", small(30)).ok());
  ASSERT_TRUE(write_district(dir / "y", small(2)).ok());
  size_t tiles = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "y/tiles/Data"))
    ++tiles;
  EXPECT_LE(tiles, 4u);
  EXPECT_FALSE(fs::exists(dir / "y/buildings/b0030.obj"));
}

TEST(Synth, FootprintsCanBeWrittenInAnotherCrs) {
  TempDir dir;
  SynthOptions o = small(3);
  o.footprint_crs = *parse_crs("EPSG:4326");
  ASSERT_TRUE(write_district(dir / "d", o).ok());
  Result<FootprintSet> fp = io::read_footprints(dir / "d/footprints.gpkg");
  ASSERT_TRUE(fp.ok());
  EXPECT_EQ(to_string(*fp->crs), "EPSG:4326");
  const Point2 q = fp->footprints[0].polygons[0].outer[0];
  EXPECT_NEAR(q[0], 117.13, 0.05);  // x = longitude (UTM zone 50N, east of 117°E)
  EXPECT_NEAR(q[1], 31.24, 0.05);
}

}  // namespace
}  // namespace semanticmesh::synth
