#include <gtest/gtest.h>

#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/mesh/repair.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

TEST(Repair, LeavesAGoodMeshAlone) {
  MeshSoup s = testing::grid_soup(3, 3, true, true);
  const MeshSoup before = s;
  const RepairReport r = repair_soup(s);
  EXPECT_FALSE(r.changed());
  EXPECT_EQ(r.summary(), "nothing to repair");
  EXPECT_EQ(s, before);
}

TEST(Repair, MergesBitIdenticalVertices) {
  MeshSoup s;  // two triangles sharing an edge, each with its own copy of the edge's ends
  s.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  s.add_triangle({0, 1, 2});
  s.add_triangle({3, 4, 5});
  EXPECT_EQ(analyze_topology(s).border_edges, 6u);
  const RepairReport r = repair_soup(s);
  EXPECT_EQ(r.merged_vertices, 2u);
  EXPECT_EQ(s.positions.size(), 4u);
  EXPECT_EQ(analyze_topology(s).border_edges, 4u);
  EXPECT_TRUE(is_polygon_mesh(s));
}

TEST(Repair, RemovesDegenerateAndDuplicateFacesAndTracksOrigins) {
  MeshSoup s = testing::grid_soup(2, 1);  // 4 faces
  s.positions.push_back({0.5, 0, 0});     // collinear with vertices 0 and 1
  s.add_triangle({0, 1, 6});              // face 4: zero area
  s.add_triangle({1, 1, 2});              // face 5: repeated vertex
  s.add_triangle(
      {s.triangles[2][0], s.triangles[2][2], s.triangles[2][1]});  // 6: reversed copy of 2
  s.add_triangle({4, 5, 2});  // face 7: a good one (top-right, new)
  const RepairReport r = repair_soup(s);
  EXPECT_EQ(r.degenerate_faces, 2u);
  EXPECT_EQ(r.duplicate_faces, 1u);
  EXPECT_EQ(s.triangles.size(), 5u);
  EXPECT_EQ(r.face_origin, (std::vector<int32_t>{0, 1, 2, 3, 7}));
  EXPECT_EQ(s.triangles.size(), s.face_group.size());
}

TEST(Repair, SplitsAPinchedVertex) {
  MeshSoup s = testing::bowtie_soup();
  ASSERT_FALSE(is_polygon_mesh(s));
  const RepairReport r = repair_soup(s);
  EXPECT_EQ(r.split_vertices, 1u);
  EXPECT_EQ(s.positions.size(), 6u);
  EXPECT_EQ(s.positions[5], s.positions[0]);  // a copy: no point moved
  EXPECT_TRUE(is_polygon_mesh(s));
  EXPECT_TRUE(build_mesh(s).ok());
}

TEST(Repair, SplitsANonManifoldEdgeWithoutLosingFaces) {
  MeshSoup s = testing::non_manifold_edge_soup();
  const RepairReport r = repair_soup(s);
  EXPECT_GT(r.split_vertices, 0u);
  EXPECT_EQ(s.triangles.size(), 3u);
  EXPECT_TRUE(is_polygon_mesh(s));
  EXPECT_EQ(analyze_topology(s).non_manifold_edges, 0u);
}

TEST(Repair, OrientsConsistentlyAndCornersKeepTheirAttributes) {
  MeshSoup s = testing::grid_soup(4, 4, true, true);
  // Flip interior face 11 with its per-corner texture coordinates (still right per corner).
  std::swap(s.triangles[11][1], s.triangles[11][2]);
  std::swap(s.triangle_texcoords[11][1], s.triangle_texcoords[11][2]);
  s.face_group[11] = 1;
  ASSERT_EQ(analyze_topology(s).inconsistent_edges, 3u);
  const RepairReport r = repair_soup(s);
  EXPECT_EQ(r.reversed_faces, 1u);
  EXPECT_EQ(analyze_topology(s).inconsistent_edges, 0u);
  EXPECT_EQ(s.face_group[11], 1);
  for (size_t f = 0; f < s.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = s.positions[s.triangles[f][k]];
      const Vec2& uv = s.texcoords[s.triangle_texcoords[f][k]];
      EXPECT_EQ(uv[0], p[0] / 4) << "face " << f << " corner " << k;
      EXPECT_EQ(uv[1], p[1] / 4) << "face " << f << " corner " << k;
    }
  }
  EXPECT_TRUE(build_mesh(s).ok());
}

TEST(Repair, SummarySaysWhatChanged) {
  RepairReport r;
  r.merged_vertices = 1;
  r.duplicate_faces = 2;
  EXPECT_EQ(r.summary(),
            "merged 1 duplicate vertex, removed 0 degenerate faces and 2 duplicate faces, added 0 "
            "vertex copies to split non-manifold vertices, reversed 0 faces");
}

}  // namespace
}  // namespace semanticmesh
