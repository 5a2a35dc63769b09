#include "semanticmesh/fusion/quality.hpp"

#include <algorithm>
#include <cmath>

namespace semanticmesh::fusion {

double triangle_quality(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab{b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const Vec3 ac{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  const Vec3 bc{c[0] - b[0], c[1] - b[1], c[2] - b[2]};
  const Vec3 n{ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
               ab[0] * ac[1] - ab[1] * ac[0]};
  const double area2 = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);  // twice the area
  auto sq = [](const Vec3& v) { return v[0] * v[0] + v[1] * v[1] + v[2] * v[2]; };
  const double sum = sq(ab) + sq(ac) + sq(bc);
  if (!(sum > 0)) return 0.0;
  return std::clamp(2.0 * std::sqrt(3.0) * area2 / sum, 0.0, 1.0);
}

QualityStats triangle_quality_stats(const MeshSoup& soup) {
  QualityStats s;
  s.faces = soup.triangles.size();
  if (s.faces == 0) return s;
  s.min = 1.0;
  double sum = 0.0;
  for (const Tri& t : soup.triangles) {
    const double q =
        triangle_quality(soup.positions[t[0]], soup.positions[t[1]], soup.positions[t[2]]);
    sum += q;
    s.min = std::min(s.min, q);
    if (q < 0.1) ++s.below_0_1;
  }
  s.mean = sum / static_cast<double>(s.faces);
  return s;
}

double face_count_ratio(size_t faces_out, size_t faces_mesh, size_t faces_components) {
  const size_t in = faces_mesh + faces_components;
  return in == 0 ? 0.0 : static_cast<double>(faces_out) / static_cast<double>(in);
}

}  // namespace semanticmesh::fusion
