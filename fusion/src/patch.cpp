#include "patch.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "semanticmesh/core/geometry.hpp"

namespace semanticmesh::fusion::detail {
namespace {

Vec3 to_vec(const Point3& p) {
  return {p.x(), p.y(), p.z()};
}

}  // namespace

Vec3 face_normal(const SurfaceMesh& sm, FaceIndex f) {
  const HalfedgeIndex h = sm.halfedge(f);
  const Vec3 a = to_vec(sm.point(sm.source(h))), b = to_vec(sm.point(sm.target(h))),
             c = to_vec(sm.point(sm.target(sm.next(h))));
  const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  Vec3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double l = std::hypot(n[0], n[1], n[2]);
  if (l > 0) {
    for (double& x : n)
      x /= l;
  }
  return n;
}

double quadric_residual(const std::vector<Vec3>& points, const Vec3& origin, const Vec3& x,
                        const Vec3& y, const Vec3& n) {
  if (points.size() < 6) return 0;
  Eigen::MatrixXd a(points.size(), 6);
  Eigen::VectorXd h(points.size());
  auto dot = [](const Vec3& p, const Vec3& q) { return p[0] * q[0] + p[1] * q[1] + p[2] * q[2]; };
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 d{points[i][0] - origin[0], points[i][1] - origin[1], points[i][2] - origin[2]};
    const double u = dot(d, x), v = dot(d, y);
    a.row(static_cast<Eigen::Index>(i)) << 1, u, v, u * u, u * v, v * v;
    h(static_cast<Eigen::Index>(i)) = dot(d, n);
  }
  const Eigen::VectorXd coef = a.colPivHouseholderQr().solve(h);
  return std::sqrt((a * coef - h).squaredNorm() / static_cast<double>(points.size()));
}

namespace {

// The faces within `radius` of `centre`, grown across edges from `seed_face`, leaving out
// those in `excluded`: in ascending order, and as bits in `taken` (one per mesh face).
std::vector<uint32_t> grow_faces(const SurfaceMesh& sm, FaceIndex seed_face, const Vec3& centre,
                                 double radius, const std::unordered_set<uint32_t>* excluded,
                                 std::vector<bool>& taken) {
  // A face counts by its closest point to the centre. Photogrammetric façades mix tiny
  // and huge triangles: selecting faces by their vertices' (Dijkstra) distance would miss
  // a huge triangle under the seed. Over a patch this small the straight distance stands
  // in for the geodesic one.
  auto face_distance = [&](FaceIndex f) {
    const HalfedgeIndex h = sm.halfedge(f);
    const Vec3 a = to_vec(sm.point(sm.source(h))), b = to_vec(sm.point(sm.target(h))),
               c = to_vec(sm.point(sm.target(sm.next(h))));
    return distance(centre, closest_point_on_triangle(centre, a, b, c));
  };
  // One bit per face of the mesh, for the faces taken and those asked about (a face
  // beyond the radius is asked from each neighbour in the patch): a dense patch holds
  // 10^4 faces, and the bits of a million-face building are 125 kB to clear.
  taken.assign(sm.num_faces(), false);
  std::vector<bool> asked(sm.num_faces(), false);
  std::vector<uint32_t> sorted{seed_face.idx()};
  taken[seed_face.idx()] = asked[seed_face.idx()] = true;
  std::vector<FaceIndex> stack{seed_face};
  while (!stack.empty()) {
    const FaceIndex f = stack.back();
    stack.pop_back();
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const FaceIndex n = sm.face(sm.opposite(h));
      if (n == SurfaceMesh::null_face() || asked[n.idx()]) continue;
      asked[n.idx()] = true;
      if (excluded && excluded->count(n.idx())) continue;
      if (face_distance(n) > radius) continue;
      taken[n.idx()] = true;
      sorted.push_back(n.idx());
      stack.push_back(n);
    }
  }
  std::sort(sorted.begin(), sorted.end());
  return sorted;
}

// The patch's boundary loops and whether it is a disk with holes. Its border: halfedges
// of patch faces whose opposite face is not in the patch, each followed to the next by
// turning round its target through patch faces. Where the faces under a component left
// out touch the rest at a single vertex, a loop passes that vertex twice: the topology is
// counted as if the vertex were split there.
void count_boundary(const SurfaceMesh& sm, const std::vector<uint32_t>& sorted,
                    const std::vector<bool>& taken, Patch& patch) {
  auto in_patch = [&](HalfedgeIndex h) {
    const FaceIndex f = sm.face(h);
    return f != SurfaceMesh::null_face() && taken[f.idx()];
  };
  auto is_patch_border = [&](HalfedgeIndex h) { return in_patch(h) && !in_patch(sm.opposite(h)); };
  std::vector<HalfedgeIndex> border;
  std::unordered_map<uint32_t, int> border_out;  // vertex -> border halfedges leaving it
  for (uint32_t fi : sorted) {
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(FaceIndex(fi)), sm)) {
      if (!is_patch_border(h)) continue;
      border.push_back(h);
      border_out[sm.source(h).idx()]++;
    }
  }
  auto next_border = [&](HalfedgeIndex h) {
    HalfedgeIndex g = sm.next(h);
    for (size_t guard = 0; !is_patch_border(g) && guard < 10000; ++guard)
      g = sm.next(sm.opposite(g));
    return g;
  };
  std::unordered_set<uint32_t> walked;
  for (HalfedgeIndex start : border) {
    if (walked.count(start.idx())) continue;
    ++patch.boundary_loops;
    HalfedgeIndex h = start;
    for (size_t guard = 0; guard <= border.size() && walked.insert(h.idx()).second; ++guard)
      h = next_border(h);
  }
  long split_vertices = 0;
  for (const auto& [v, count] : border_out)
    split_vertices += count - 1;
  // Each face has three halfedges; an inner edge is two of them, a border edge one.
  const auto V = static_cast<long>(patch.vertices.size()),
             F = static_cast<long>(patch.faces.size()),
             E = (3 * F + static_cast<long>(border.size())) / 2;
  const long chi = V + split_vertices - E + F;
  patch.is_planar = chi == 2 - patch.boundary_loops;
}

}  // namespace

Patch select_patch(const Mesh& mesh, FaceIndex seed_face, const Vec3& seed_point,
                   const Vec3& centre, double radius,
                   const std::unordered_set<uint32_t>* excluded) {
  const SurfaceMesh& sm = mesh.surface();
  Patch patch;
  std::vector<bool> taken;
  const std::vector<uint32_t> sorted = grow_faces(sm, seed_face, centre, radius, excluded, taken);
  // The local copy, in the faces' ascending order: vertices numbered as first met.
  patch.local.reserve(2 * sorted.size());
  for (uint32_t fi : sorted) {
    const FaceIndex f(fi);
    patch.faces.push_back(f);
    Tri t{};
    int k = 0;
    std::array<Vec2, 3> uv{};
    for (HalfedgeIndex h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      const VertexIndex v = sm.target(h);
      auto [it, fresh] =
          patch.local.try_emplace(v.idx(), static_cast<int32_t>(patch.vertices.size()));
      if (fresh) {
        patch.vertices.push_back(v);
        patch.geometry.positions.push_back(to_vec(sm.point(v)));
      }
      uv[k] = mesh.uv()[h];
      t[k++] = it->second;
    }
    patch.geometry.triangles.push_back(t);
    patch.face_uv.push_back(uv);
  }
  count_boundary(sm, sorted, taken, patch);
  // The seed vertex: the seed face's corner nearest to the seed point.
  double nearest = 1e300;
  for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(seed_face), sm)) {
    const double d = distance(to_vec(sm.point(v)), seed_point);
    if (d < nearest) {
      nearest = d;
      patch.geometry.seed = patch.local.at(v.idx());
    }
  }
  return patch;
}

}  // namespace semanticmesh::fusion::detail
