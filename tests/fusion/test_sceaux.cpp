// A real photogrammetric surface: windows fused onto the Sceaux Castle mesh of
// ../shared/data (OpenMVS output: noisy, uneven triangles, an open border, 8 pairs of
// self-intersecting faces), at the spots of tests/data/sceaux_placements.geojson
// (building "sceaux-facade", picked by tests/data/pick_sceaux_windows.py). Skipped when
// the data is absent.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include "semanticmesh/core/geometry_checks.hpp"
#include "semanticmesh/core/repair.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/fusion/fuse_building.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/fusion/quality.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/synth/components.hpp"
#include "test_support.hpp"

namespace semanticmesh::fusion {
namespace {

namespace fs = std::filesystem;

// A self-intersecting pair by the corners of its two faces, so pairs can be compared
// across meshes whose face numbers differ.
using FaceCorners = std::array<Vec3, 3>;
std::set<std::pair<FaceCorners, FaceCorners>> intersecting_pairs(const MeshSoup& s) {
  const auto corners = [&](int32_t f) {
    FaceCorners c{s.positions[s.triangles[f][0]], s.positions[s.triangles[f][1]],
                  s.positions[s.triangles[f][2]]};
    std::sort(c.begin(), c.end());
    return c;
  };
  std::set<std::pair<FaceCorners, FaceCorners>> pairs;
  for (const auto& [a, b] : find_self_intersections(s).face_pairs)
    pairs.insert(std::minmax(corners(a), corners(b)));
  return pairs;
}

TEST(RealData, FusesASetOfWindowsOntoTheSceauxFacade) {
  const fs::path data = testing::shared_data_dir();
  if (data.empty() || !fs::exists(data / "sceaux/scene_mesh.ply")) {
    GTEST_SKIP() << "../shared/data/sceaux is absent";
  }
  Result<MeshSoup> soup = io::read_mesh(data / "sceaux/scene_mesh.ply");
  ASSERT_TRUE(soup.ok());
  // What the real mesh brings: nothing to repair, one hole (a 45-edge border loop),
  // 8 pairs of faces that cut through each other, no texture.
  const TopologyReport before = analyze_topology(*soup);
  EXPECT_EQ(before.border_loops, 1u);
  EXPECT_EQ(before.border_edges, 45u);
  EXPECT_EQ(before.non_manifold_edges + before.non_manifold_vertices + before.inconsistent_edges +
                before.degenerate_faces + before.duplicate_faces,
            0u);
  const RepairReport repair = [&] {
    MeshSoup copy = *soup;
    return repair_soup(copy);
  }();
  EXPECT_EQ(repair.summary(), "nothing to repair");
  const auto pairs_before = intersecting_pairs(*soup);
  EXPECT_EQ(pairs_before.size(), 8u);
  EXPECT_FALSE(soup->has_texcoords());

  Result<PlacementSet> placements = io::read_placements(fs::path(SEMANTICMESH_SOURCE_DIR) /
                                                        "tests/data/sceaux_placements.geojson");
  ASSERT_TRUE(placements.ok());
  std::vector<Placement> windows;
  for (const Placement& p : placements->placements) {
    if (p.building == "sceaux-facade") windows.push_back(p);
  }
  ASSERT_EQ(windows.size(), 22u);
  Result<Mesh> mesh = build_mesh(*soup);
  ASSERT_TRUE(mesh.ok());
  const std::vector<Component> library = synth::default_component_library();
  BuildingFuseOptions options;
  options.building = "sceaux-facade";
  const BuildingFuseResult r = fuse_building(*mesh, windows, library, options);
  ASSERT_EQ(r.components.size(), windows.size());

  const MeshSoup out = to_soup(*mesh);
  size_t window_faces = 0;
  for (const Component& c : library) {
    if (c.spec.name == "window") window_faces = c.mesh.face_count();
  }
  std::map<std::string, size_t> frames;
  size_t fused = 0;
  for (size_t i = 0; i < r.components.size(); ++i) {
    const ComponentResult& c = r.components[i];
    const Placement& p = windows[r.placement[i]];
    if (p.expect == "reject") {
      EXPECT_EQ(c.status, ComponentResult::Status::Rejected) << p.id;
      EXPECT_EQ(c.reason, "the rim crosses a sharp edge (a roof edge or a building corner)");
      continue;
    }
    ASSERT_EQ(c.status, ComponentResult::Status::Fused) << p.id << ": " << c.reason;
    ++fused;
    ++frames[c.frames];
    // No texture to take: the library's look, and the report says why.
    EXPECT_EQ(c.texture, "library");
    EXPECT_FALSE(c.texture_reason.empty());
    // Intact: the group is one manifold disk with at least the library's faces.
    const MeshSoup group = extract_group(out, c.group);
    const TopologyReport t = analyze_topology(group);
    const auto euler = static_cast<long>(group.positions.size()) - static_cast<long>(t.edges) +
                       static_cast<long>(group.face_count());
    EXPECT_GE(group.face_count(), window_faces) << p.id;
    EXPECT_EQ(t.components, 1u) << p.id;
    EXPECT_EQ(t.border_loops, 1u) << p.id;
    EXPECT_EQ(euler, 1) << p.id;
    EXPECT_EQ(t.non_manifold_edges + t.non_manifold_vertices + t.inconsistent_edges, 0u) << p.id;
  }
  EXPECT_EQ(fused, 21u);

  // The output: manifold, the same single hole, the same 8 intersecting pairs and no new
  // ones (the fusion validates every patch against its surroundings).
  const TopologyReport after = analyze_topology(out);
  EXPECT_EQ(after.border_loops, 1u);
  EXPECT_EQ(after.border_edges, 45u);
  EXPECT_EQ(after.non_manifold_edges + after.non_manifold_vertices + after.inconsistent_edges +
                after.degenerate_faces + after.duplicate_faces + after.isolated_vertices,
            0u);
  EXPECT_EQ(after.components, 1u);
  EXPECT_TRUE(build_mesh(out).ok());
  EXPECT_EQ(intersecting_pairs(out), pairs_before);
  const QualityStats q_before = triangle_quality_stats(*soup),
                     q_after = triangle_quality_stats(out);
  std::printf(
      "Sceaux: %zu of %zu windows fused (%zu surface frames, %zu component frames); "
      "faces %zu -> %zu (gamma %.3f); triangle quality mean %.3f -> %.3f, min %.4f -> "
      "%.4f, below 0.1: %zu -> %zu\n",
      fused, windows.size(), frames["surface"], frames["component"], soup->face_count(),
      out.face_count(),
      face_count_ratio(out.face_count(), soup->face_count(), r.library_faces_fused), q_before.mean,
      q_after.mean, q_before.min, q_after.min, q_before.below_0_1, q_after.below_0_1);
}

}  // namespace
}  // namespace semanticmesh::fusion
