#pragma once
// Triangle quality for the α metric (method.md, eq. 8): q = 4√3·A / (l1² + l2² + l3²),
// 1 for an equilateral triangle, 0 for a degenerate one. Chosen because it is scale
// invariant, cheap, and the measure most mesh-quality literature calls "shape quality".

#include <cstddef>

#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::fusion {

double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c);

struct QualityStats {
  double mean = 0.0;
  double min = 0.0;
  size_t below_0_1 = 0;  // slivers: q < 0.1
  size_t faces = 0;
};

QualityStats triangle_quality_stats(const MeshSoup& soup);

// γ = f(S') / (f(S) + f(Q)): output faces over input faces (mesh plus components).
double face_count_ratio(size_t faces_out, size_t faces_mesh, size_t faces_components);

}  // namespace semanticmesh::fusion
