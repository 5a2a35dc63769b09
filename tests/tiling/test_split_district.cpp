// The splitter on a synthetic district, against the district's own building meshes: the
// issue's bar for `split`.

#include <gtest/gtest.h>

#include <map>

#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/tileset.hpp"
#include "semanticmesh/synth/district.hpp"
#include "semanticmesh/tiling/footprint_index.hpp"
#include "semanticmesh/tiling/split.hpp"
#include "test_support.hpp"

namespace semanticmesh::tiling {
namespace {

namespace fs = std::filesystem;

struct SplitRun {
  std::map<std::string, SplitBuilding> buildings;
  std::vector<TileAccount> accounts;
  std::vector<std::string> empty;
  size_t max_waiting = 0;
};

// What `semanticmesh split` does, in memory: layout, extents, footprints, tiles in order.
SplitRun split_district(const fs::path& district, const fs::path& footprints) {
  SplitRun run;
  Result<io::TileSetLayout> layout = io::read_tileset_layout(district / "tiles");
  EXPECT_TRUE(layout.ok());
  Result<FootprintSet> read = io::read_footprints(footprints);
  EXPECT_TRUE(read.ok());
  Result<FootprintSet> local = footprints_in_frame(*read, layout->frame);
  EXPECT_TRUE(local.ok());
  std::vector<TileExtent> extents;
  for (const io::TileFiles& t : layout->tiles) {
    Result<Bounds> b = io::scan_obj_bounds(t.files.at(0));
    EXPECT_TRUE(b.ok());
    extents.push_back({t.name, {b->min[0], b->min[1]}, {b->max[0], b->max[1]}});
  }
  Splitter splitter(layout->frame, local->footprints, extents);
  for (size_t k : splitter.visit_order()) {
    Result<MeshSoup> mesh = io::read_obj(layout->tiles[k].files.at(0));
    EXPECT_TRUE(mesh.ok());
    TileOutput out = splitter.add_tile(k, *mesh);
    run.accounts.push_back(out.account);
    for (SplitBuilding& b : out.released)
      run.buildings.emplace(b.id, std::move(b));
  }
  EXPECT_TRUE(splitter.finish().empty());
  run.empty = splitter.empty_footprints();
  run.max_waiting = splitter.max_waiting();
  return run;
}

MeshSoup in_global_xy(MeshSoup soup) {  // frame origin added back, for comparisons
  const Vec3 o = soup.frame ? soup.frame->origin : Vec3{0, 0, 0};
  for (Vec3& p : soup.positions)
    p = {p[0] + o[0] - 512000, p[1] + o[1] - 3456000, p[2] + o[2]};
  return soup;
}

TEST(SplitDistrict, BuildingsMatchTheDistrictsOwnAndEveryFaceIsAccountedFor) {
  testing::TempDir dir;
  synth::SynthOptions o;
  o.buildings = 12;
  o.seed = 3;
  ASSERT_TRUE(synth::write_district(dir / "d", o).ok());
  o.footprint_crs = *parse_crs("EPSG:4326");
  ASSERT_TRUE(synth::write_district(dir / "geo", o).ok());

  const SplitRun run = split_district(dir / "d", dir / "d/footprints.gpkg");
  EXPECT_TRUE(run.empty.empty());
  ASSERT_EQ(run.buildings.size(), 12u);
  size_t several_tiles = 0;
  for (const auto& [id, b] : run.buildings) {
    Result<MeshSoup> own = io::read_obj(dir / "d/buildings" / (id + ".obj"));
    ASSERT_TRUE(own.ok()) << id;
    const MeshSoup a = in_global_xy(b.mesh), c = in_global_xy(*own);
    const double h = fusion::hausdorff_distance(a, c, {0.1});
    EXPECT_LE(h, 0.01) << id;
    EXPECT_LE(analyze_topology(b.mesh).border_loops, analyze_topology(*own).border_loops) << id;
    EXPECT_TRUE(b.complete);
    several_tiles += b.tiles.size() > 1;
  }
  EXPECT_GE(several_tiles, 2u);  // the seams are exercised
  for (const TileAccount& t : run.accounts) {
    EXPECT_EQ(t.faces_to_buildings + t.faces_to_remainder, t.faces_in) << t.name;
    EXPECT_NEAR(t.area_to_buildings + t.area_to_remainder, t.area_in, 1e-6 * t.area_in) << t.name;
  }
  std::printf("max buildings waiting: %zu of %zu\n", run.max_waiting, run.buildings.size());

  // Footprints in EPSG:4326 (the same district otherwise) give the same split.
  const SplitRun geo = split_district(dir / "d", dir / "geo/footprints.gpkg");
  ASSERT_EQ(geo.buildings.size(), run.buildings.size());
  for (const auto& [id, b] : run.buildings) {
    ASSERT_TRUE(geo.buildings.count(id)) << id;
    EXPECT_EQ(geo.buildings.at(id).faces, b.faces) << id;
    EXPECT_EQ(geo.buildings.at(id).mesh.positions, b.mesh.positions) << id;
  }
  for (size_t k = 0; k < run.accounts.size(); ++k)
    EXPECT_EQ(geo.accounts[k].faces_to_buildings, run.accounts[k].faces_to_buildings);
}

}  // namespace
}  // namespace semanticmesh::tiling
