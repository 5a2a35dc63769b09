// The default component library: each component one oriented surface whose only border
// is its rim, facing out of the wall; the cornice bent over its edge.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/synth/components.hpp"

using namespace semanticmesh;

namespace {

Vec3 face_normal(const MeshSoup& m, const Tri& t) {
  return cross(sub(m.positions[t[1]], m.positions[t[0]]),
               sub(m.positions[t[2]], m.positions[t[0]]));
}

Vec3 centroid(const MeshSoup& m, const Tri& t) {
  return scale(add(add(m.positions[t[0]], m.positions[t[1]]), m.positions[t[2]]), 1.0 / 3);
}

}  // namespace

TEST(Library, EveryComponentIsOneOrientedSurfaceBoundedByItsRim) {
  for (const Component& c : synth::default_component_library()) {
    SCOPED_TRACE(c.spec.name);
    const auto loops = border_loops(c.mesh);
    ASSERT_EQ(loops.size(), 1u);
    // Oriented and manifold: every directed edge once, every inner edge both ways.
    std::map<std::pair<int32_t, int32_t>, int> directed;
    for (const Tri& t : c.mesh.triangles) {
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(++directed[std::make_pair(t[k], t[(k + 1) % 3])], 1);
    }
    size_t border = 0;
    for (const auto& [e, n] : directed)
      border += directed.count({e.second, e.first}) == 0;
    EXPECT_EQ(border, loops[0].size());
    // Its size is the rim's extent in the component frame.
    double lo_x = 1e9, hi_x = -1e9, lo_y = 1e9, hi_y = -1e9;
    for (int32_t v : loops[0]) {
      lo_x = std::min(lo_x, c.mesh.positions[v][0]);
      hi_x = std::max(hi_x, c.mesh.positions[v][0]);
      lo_y = std::min(lo_y, c.mesh.positions[v][1]);
      hi_y = std::max(hi_y, c.mesh.positions[v][1]);
    }
    EXPECT_NEAR(hi_x - lo_x, c.spec.width, 1e-9);
    EXPECT_NEAR(hi_y - lo_y, c.spec.height, 1e-9);
  }
}

TEST(Library, TheCorniceIsBentOverItsEdgeAndFacesOut) {
  const std::vector<Component> lib = synth::default_component_library();
  const auto it = std::find_if(lib.begin(), lib.end(),
                               [](const Component& c) { return c.spec.name == "cornice"; });
  ASSERT_NE(it, lib.end());
  const MeshSoup& m = it->mesh;
  EXPECT_EQ(it->spec.semantic, SemanticClass::BuildingInstallation);
  // The rim lies on the two faces of a right-angled edge: z = -|y| in the component frame
  // (the bisector is z); half of it on each face, 0.3 m from the edge.
  const auto loops = border_loops(m);
  ASSERT_EQ(loops.size(), 1u);
  int on_first = 0, on_second = 0;
  for (int32_t v : loops[0]) {
    const Vec3& p = m.positions[v];
    EXPECT_NEAR(p[2], -std::abs(p[1]), 1e-12);
    EXPECT_LE(std::abs(p[1]), 0.3 * std::sqrt(0.5) + 1e-12);
    on_first += p[1] < -1e-9;
    on_second += p[1] > 1e-9;
  }
  EXPECT_EQ(on_first, on_second);
  EXPECT_GE(on_first, 15);  // a vertex every 0.2 m along the 3 m band
  // Every face faces away from the edge (the x axis): the band outward, the ends along x.
  for (const Tri& t : m.triangles) {
    const Vec3 n = normalized(face_normal(m, t)), c = centroid(m, t);
    if (std::abs(n[0]) > 0.99) {
      EXPECT_GT(n[0] * c[0], 0) << "an end cap faces into the band";
    } else {
      EXPECT_GT(dot(n, Vec3{0, c[1], c[2]}), 0) << "a band face faces the edge";
    }
  }
}
