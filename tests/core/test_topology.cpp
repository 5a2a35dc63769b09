#include <gtest/gtest.h>

#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/topology.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

using testing::grid_soup;

TEST(Topology, GridIsADiskWithOneBorderLoop) {
  const TopologyReport t = analyze_topology(grid_soup(3, 2));
  EXPECT_EQ(t.border_edges, 10u);      // 2 (3 + 2)
  EXPECT_EQ(t.edges, 12u + 12u - 1u);  // Euler: E = V + F - 1 for a disk
  EXPECT_EQ(t.border_loops, 1u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_EQ(t.components, 1u);
  EXPECT_EQ(t.isolated_vertices, 0u);
}

TEST(Topology, ClosedTetrahedronHasNoBorder) {
  const TopologyReport t = analyze_topology(testing::tetrahedron_soup());
  EXPECT_EQ(t.edges, 6u);
  EXPECT_EQ(t.border_edges, 0u);
  EXPECT_EQ(t.border_loops, 0u);
  EXPECT_EQ(t.components, 1u);
}

TEST(Topology, CountsComponentsLoopsAndIsolatedVertices) {
  MeshSoup s = grid_soup(2, 2);
  const auto offset = static_cast<int32_t>(s.positions.size());
  for (const Vec3& p : grid_soup(1, 1).positions)
    s.positions.push_back({p[0] + 10, p[1], p[2]});
  for (const Tri& t : grid_soup(1, 1).triangles)
    s.add_triangle({t[0] + offset, t[1] + offset, t[2] + offset});
  s.positions.push_back({99, 99, 99});
  const TopologyReport t = analyze_topology(s);
  EXPECT_EQ(t.components, 2u);
  EXPECT_EQ(t.border_loops, 2u);
  EXPECT_EQ(t.isolated_vertices, 1u);
}

TEST(Topology, FindsANonManifoldEdge) {
  MeshSoup s = testing::non_manifold_edge_soup();
  const TopologyReport t = analyze_topology(s);
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_EQ(t.border_edges, 6u);
}

TEST(Topology, FindsAPinchedVertex) {
  MeshSoup s = testing::bowtie_soup();
  const TopologyReport t = analyze_topology(s);
  EXPECT_EQ(t.non_manifold_vertices, 1u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.border_loops, 2u);  // as after splitting the pinch
  EXPECT_EQ(t.components, 1u);
}

TEST(Topology, FindsInconsistentOrientationDegenerateAndDuplicateFaces) {
  MeshSoup s = grid_soup(1, 1);                     // faces {0,1,3} and {0,3,2}
  std::swap(s.triangles[1][1], s.triangles[1][2]);  // flip the second face
  EXPECT_EQ(analyze_topology(s).inconsistent_edges, 1u);

  MeshSoup d = grid_soup(1, 1);
  d.add_triangle({0, 0, 1});
  d.add_triangle(d.triangles[0]);
  const TopologyReport t = analyze_topology(d);
  EXPECT_EQ(t.degenerate_faces, 1u);
  EXPECT_EQ(t.duplicate_faces, 1u);
  // The copy runs along face 0's two border edges the same way (inconsistent) and makes
  // its diagonal a three-face edge.
  EXPECT_EQ(t.inconsistent_edges, 2u);
  EXPECT_EQ(t.non_manifold_edges, 1u);
}

TEST(Topology, BorderLoopsAreVertexSequencesAgainstTheFaces) {
  const MeshSoup s = grid_soup(2, 1);  // vertices 0 1 2 / 3 4 5, faces facing +z
  const auto loops = border_loops(s);
  ASSERT_EQ(loops.size(), 1u);
  ASSERT_EQ(loops[0].size(), 6u);
  // Against the counter-clockwise faces: clockwise seen from +z, starting at vertex 0.
  EXPECT_EQ(loops[0], (std::vector<int32_t>{0, 3, 4, 5, 2, 1}));
  EXPECT_TRUE(border_loops(testing::tetrahedron_soup()).empty());
  EXPECT_EQ(border_loops(testing::bowtie_soup()).size(), 2u);
}

}  // namespace
}  // namespace semanticmesh

namespace semanticmesh {
namespace {

// A quad stored as glTF and OSGB store it on a texture seam: each triangle with its own
// copies of the shared corners. Welded, the two triangles share an edge again; texture
// coordinates stay per corner; nearly equal positions stay apart.
TEST(MergeIdenticalPositions, JoinsBitIdenticalCornersOnly) {
  MeshSoup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0},    {0, 0, 0},
                 {1, 1, 0}, {0, 1, 0}, {-0.0, 1, 0}, {1 + 1e-12, 0, 0}};
  s.texcoords = {{0, 0}, {1, 0}, {1, 1}, {0.5, 0}, {1, 1}, {0, 1}};
  s.add_triangle({0, 1, 2}, kNone, kNone, {0, 1, 2});
  s.add_triangle({3, 4, 5}, kNone, kNone, {3, 4, 5});
  EXPECT_EQ(analyze_topology(s).border_edges, 6u);
  EXPECT_EQ(merge_identical_positions(s), 3u);  // 3, 4 and -0.0's twin 6
  EXPECT_EQ(s.positions,
            (std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1 + 1e-12, 0, 0}}));
  EXPECT_EQ(s.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(s.triangle_texcoords[1], (Tri{3, 4, 5}));
  EXPECT_EQ(analyze_topology(s).border_edges, 4u);
  EXPECT_EQ(merge_identical_positions(s), 0u);
  EXPECT_EQ(check_invariants(s), "");
}

}  // namespace
}  // namespace semanticmesh
