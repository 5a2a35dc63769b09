#include <gtest/gtest.h>

#include "semanticmesh/mesh/mesh.hpp"
#include "test_support.hpp"

namespace semanticmesh {
namespace {

// Rotates a triangle (keeping orientation) so its smallest index comes first.
Tri canonical(const Tri& t) {
  const int m = t[0] < t[1] ? (t[0] < t[2] ? 0 : 2) : (t[1] < t[2] ? 1 : 2);
  return {t[m], t[(m + 1) % 3], t[(m + 2) % 3]};
}

TEST(Mesh, BuildsWithPerCornerTextureMaterialAndGroup) {
  MeshSoup soup = testing::grid_soup(4, 3, true, true);
  soup.frame = LocalFrame{*parse_crs("EPSG:32650"), {500000, 4000000, 12}};
  Result<Mesh> built = build_mesh(soup);
  ASSERT_TRUE(built.ok());
  const Mesh& mesh = *built;
  const SurfaceMesh& sm = mesh.surface();
  EXPECT_EQ(sm.number_of_vertices(), 20u);
  EXPECT_EQ(sm.number_of_faces(), 24u);
  EXPECT_EQ(mesh.groups().size(), 2u);
  EXPECT_EQ(mesh.frame(), soup.frame);

  size_t checked = 0;
  for (FaceIndex f : sm.faces()) {
    EXPECT_EQ(mesh.material()[f], 0);
    const Tri& t = soup.triangles[f.idx()];
    EXPECT_EQ(mesh.group()[f], soup.face_group[f.idx()]);
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const Point3& p = sm.point(sm.target(h));
      const Vec2& uv = mesh.uv()[h];  // the grid's uv is position / size
      EXPECT_EQ(uv[0], p.x() / 4);
      EXPECT_EQ(uv[1], p.y() / 3);
      EXPECT_TRUE(sm.target(h).idx() == static_cast<uint32_t>(t[0]) ||
                  sm.target(h).idx() == static_cast<uint32_t>(t[1]) ||
                  sm.target(h).idx() == static_cast<uint32_t>(t[2]));
      ++checked;
    }
  }
  EXPECT_EQ(checked, 72u);
}

TEST(Mesh, RoundTripsThroughSoup) {
  const MeshSoup soup = testing::grid_soup(5, 2, true, true);
  Result<Mesh> built = build_mesh(soup);
  ASSERT_TRUE(built.ok());
  const MeshSoup back = to_soup(*built);
  EXPECT_EQ(back.positions, soup.positions);
  ASSERT_EQ(back.triangles.size(), soup.triangles.size());
  for (size_t f = 0; f < soup.triangles.size(); ++f) {
    EXPECT_EQ(canonical(back.triangles[f]), canonical(soup.triangles[f]));
    for (int k = 0; k < 3; ++k) {
      // Whatever the rotation, each corner keeps its own texture coordinate.
      const int32_t v = back.triangles[f][k];
      const Vec2& uv = back.texcoords[back.triangle_texcoords[f][k]];
      EXPECT_EQ(uv, soup.texcoords[v]);
    }
  }
  EXPECT_EQ(back.texcoords.size(), soup.texcoords.size());  // shared by value again
  EXPECT_EQ(back.face_group, soup.face_group);
  EXPECT_EQ(back.face_material, soup.face_material);
  EXPECT_EQ(back.materials, soup.materials);
  EXPECT_EQ(back.groups, soup.groups);
}

TEST(Mesh, CopiesAndMovesKeepTheirOwnProperties) {
  Result<Mesh> built = build_mesh(testing::grid_soup(2, 2, true, true));
  ASSERT_TRUE(built.ok());
  Mesh copy = *built;
  const FaceIndex f0(0);
  copy.group()[f0] = 1;
  copy.uv()[copy.surface().halfedge(f0)] = {7, 7};
  EXPECT_EQ(built->group()[f0], 0);
  EXPECT_NE(built->uv()[built->surface().halfedge(f0)][0], 7);
  Mesh moved = std::move(copy);
  EXPECT_EQ(moved.group()[f0], 1);
  EXPECT_EQ(moved.uv()[moved.surface().halfedge(f0)][0], 7);
  Mesh assigned;
  assigned = moved;
  assigned.group()[f0] = 0;
  EXPECT_EQ(moved.group()[f0], 1);
  EXPECT_EQ(assigned.surface().number_of_faces(), 8u);
}

TEST(Mesh, RefusesANonManifoldSoupAndSaysHowToRepair) {
  MeshSoup s = testing::non_manifold_edge_soup();
  Result<Mesh> built = build_mesh(s);
  ASSERT_FALSE(built.ok());
  const std::string& msg = built.diagnostics.items().at(0).message;
  EXPECT_NE(msg.find("1 non-manifold edges"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--repair"), std::string::npos) << msg;
  // A mesh in memory: no file or line (the caller that read it names them).
  EXPECT_EQ(built.diagnostics.error_count(), 1u);
  EXPECT_TRUE(testing::has_error(built.diagnostics, "", 0,
                                 "not an oriented 2-manifold (1 non-manifold edges, "));
}

TEST(Mesh, RefusesOutOfRangeIndices) {
  MeshSoup s = testing::grid_soup(1, 1);
  s.triangles[0][2] = 99;
  const Result<Mesh> built = build_mesh(s);
  EXPECT_FALSE(built.ok());
  EXPECT_TRUE(testing::has_error(built.diagnostics, "", 0,
                                 "inconsistent mesh data: face 0: position index out of range"));
}

}  // namespace
}  // namespace semanticmesh

namespace semanticmesh {
namespace {

// Two reads of one tile file hold equal images in different buffers: equal materials.
TEST(Material, EmbeddedImagesCompareByContent) {
  Material a, b;
  a.texture_bytes = std::make_shared<const std::string>("\xFF\xD8 one");
  b.texture_bytes = std::make_shared<const std::string>("\xFF\xD8 one");
  EXPECT_EQ(a, b);
  b.texture_bytes = std::make_shared<const std::string>("\xFF\xD8 two");
  EXPECT_NE(a, b);
  b.texture_bytes.reset();
  EXPECT_NE(a, b);
  a.texture_bytes.reset();
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace semanticmesh
