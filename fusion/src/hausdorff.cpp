#include "semanticmesh/fusion/hausdorff.hpp"

#include "semanticmesh/core/soup_edit.hpp"

// Why not CGAL::Polygon_mesh_processing::approximate_Hausdorff_distance (distance.h,
// CGAL 5.5)? It samples, and measures distances to, a whole TriangleMesh (a FaceListGraph
// such as Surface_mesh): every soup, and every group of one, would first have to pass
// build_mesh(), which refuses the non-manifold or unoriented soups a fused result or a
// reference model may well be. Its default sampling is random (seeded from std::time()
// unless random_seed is given); its use_grid_sampling option is deterministic but covers
// all faces of the mesh, not a range of them, and the soup variant sample_triangle_soup()
// does not sample edges. So the sampling is ours; CGAL gives the AABB tree.
// The tree over triangles reaches closest points through the kernel's projection onto a
// triangle, whose degenerate-triangle branch (CGAL 5.5) picks the covering segment by the
// largest *signed* coordinate difference: for the collinear face (-1,0,0), (0,0,0),
// (-2,0,0) it measures against [-1, 0] only, and the corner (-2,0,0) comes out at distance
// 1 from its own face. So collinear faces go into a segment tree of their own.

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "semanticmesh/mesh/mesh.hpp"

namespace semanticmesh::fusion {
namespace {

Point3 point(const Vec3& p) {
  return {p[0], p[1], p[2]};
}

// A proper triangle of a soup, by its face index: 16 bytes a face in the tree, where a
// Triangle_3 copy took 72 more (a level of detail searches 500k faces of its children).
// The triangle is made from the soup's positions when the tree asks for it.
struct SoupFace {
  const MeshSoup* soup = nullptr;
  int32_t face = 0;
};
using FaceList = std::vector<SoupFace>;
class SoupTrianglePrimitive {
 public:
  using Id = int32_t;
  using Point = Point3;
  using Datum = Kernel::Triangle_3;

  SoupTrianglePrimitive() = default;
  explicit SoupTrianglePrimitive(FaceList::const_iterator it) : face_(*it) {}
  Id id() const { return face_.face; }
  Datum datum() const {
    const Tri& t = face_.soup->triangles[face_.face];
    return {point(face_.soup->positions[t[0]]), point(face_.soup->positions[t[1]]),
            point(face_.soup->positions[t[2]])};
  }
  Point reference_point() const {
    return point(face_.soup->positions[face_.soup->triangles[face_.face][0]]);
  }

 private:
  SoupFace face_;
};

// Segments are few (collinear faces): copied by value.
using SegmentList = std::vector<Kernel::Segment_3>;
using TriangleTree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, SoupTrianglePrimitive>>;
using SegmentTree = CGAL::AABB_tree<
    CGAL::AABB_traits<Kernel, CGAL::AABB_segment_primitive<Kernel, SegmentList::const_iterator>>>;

constexpr double kInfinity = std::numeric_limits<double>::infinity();
// Grid steps per face at most: only faces longer than 2^20 spacings (21 km at 2 cm) are
// sampled more coarsely than asked, and the step count stays an exact integer.
constexpr double kMaxDivisions = 1 << 20;

double squared_length(const Vec3& a, const Vec3& b) {
  const double x = b[0] - a[0], y = b[1] - a[1], z = b[2] - a[2];
  return x * x + y * y + z * z;
}

bool finite_face(const MeshSoup& soup, const Tri& t) {
  for (const int32_t v : t) {
    for (const double c : soup.positions[v]) {
      if (!std::isfinite(c)) return false;
    }
  }
  return true;
}

bool has_finite_face(const MeshSoup& soup) {
  return std::any_of(soup.triangles.begin(), soup.triangles.end(),
                     [&](const Tri& t) { return finite_face(soup, t); });
}

// The number of grid steps that makes each step of `length` at most `spacing` (at least 1).
int64_t divisions(double length, double spacing) {
  const double n = std::ceil(length / spacing);
  if (!(spacing > 0) || !std::isfinite(n)) return 1;
  return static_cast<int64_t>(std::clamp(n, 1.0, kMaxDivisions));
}

// Calls visit(Point3) for every sample of the soup's finite faces: each referenced vertex
// once; on each face the grid points (k·p0 + i·p1 + j·p2) / n, i + j + k = n, other than
// the corners, with n steps of at most `spacing` along the longest edge (so along all
// three); and the edge midpoints where n is odd (where n is even they are grid points).
// Edges shared by two faces are sampled by both, each at its face's step.
template <class Visit>
void for_each_sample(const MeshSoup& soup, double spacing, double vertices_only_below,
                     Visit&& visit) {
  std::vector<char> seen(soup.positions.size(), 0);
  for (const Tri& t : soup.triangles) {
    if (!finite_face(soup, t)) continue;
    for (const int32_t v : t) {
      if (seen[v]) continue;
      seen[v] = 1;
      visit(point(soup.positions[v]));
    }
    const Vec3& p0 = soup.positions[t[0]];
    const Vec3& p1 = soup.positions[t[1]];
    const Vec3& p2 = soup.positions[t[2]];
    const double longest = std::sqrt(
        std::max({squared_length(p0, p1), squared_length(p1, p2), squared_length(p2, p0)}));
    if (longest < vertices_only_below) continue;
    const int64_t n = divisions(longest, spacing);
    const double step = 1.0 / static_cast<double>(n);
    // Edge points as a + s·(b - a), interior ones as p0 + u·(p1 - p0) + v·(p2 - p0): where
    // a coordinate is constant along an edge or over a face, so is the sample's, exactly.
    auto on_edge = [&](const Vec3& a, const Vec3& b, double s) {
      return Point3(a[0] + s * (b[0] - a[0]), a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]));
    };
    for (const auto& [a, b] : {std::pair{&p0, &p1}, {&p1, &p2}, {&p2, &p0}}) {
      for (int64_t m = 1; m < n; ++m)
        visit(on_edge(*a, *b, static_cast<double>(m) * step));
      if (n % 2 == 1) visit(on_edge(*a, *b, 0.5));
    }
    for (int64_t i = 1; i + 1 < n; ++i) {
      const double u = static_cast<double>(i) * step;
      for (int64_t j = 1; i + j < n; ++j) {
        const double v = static_cast<double>(j) * step;
        visit(Point3(p0[0] + u * (p1[0] - p0[0]) + v * (p2[0] - p0[0]),
                     p0[1] + u * (p1[1] - p0[1]) + v * (p2[1] - p0[1]),
                     p0[2] + u * (p1[2] - p0[2]) + v * (p2[2] - p0[2])));
      }
    }
  }
}

// The surface of a soup's finite faces for exact point-to-surface distances: proper
// triangles in one AABB tree, collinear ones as the segment between their two farthest
// corners in another (a point-like face is a zero-length segment).
class Surface {
 public:
  explicit Surface(const MeshSoup& soup) : soup_(soup) {
    FaceList faces;
    for (size_t f = 0; f < soup.triangles.size(); ++f) {
      const Tri& t = soup.triangles[f];
      if (!finite_face(soup, t)) continue;
      const Point3 p[3] = {point(soup.positions[t[0]]), point(soup.positions[t[1]]),
                           point(soup.positions[t[2]])};
      if (!CGAL::collinear(p[0], p[1], p[2])) {
        faces.push_back({&soup, static_cast<int32_t>(f)});
        continue;
      }
      int far = 0;  // the segment p[far], p[(far + 1) % 3] is the longest
      for (int e = 1; e < 3; ++e) {
        if (CGAL::squared_distance(p[e], p[(e + 1) % 3]) >
            CGAL::squared_distance(p[far], p[(far + 1) % 3])) {
          far = e;
        }
      }
      segments_.emplace_back(p[far], p[(far + 1) % 3]);
    }
    // Queries carry their own hint (the previous sample's closest point, usually on the
    // same or a neighbouring face), so the trees need no k-d tree for a first guess.
    triangle_tree_.do_not_accelerate_distance_queries();
    segment_tree_.do_not_accelerate_distance_queries();
    triangle_tree_.insert(faces.begin(), faces.end());
    segment_tree_.insert(segments_.begin(), segments_.end());
    triangle_tree_.build();
    segment_tree_.build();
    if (!faces.empty()) first_face_ = faces.front().face;
  }
  Surface(const Surface&) = delete;  // the trees point into the list and the soup
  Surface& operator=(const Surface&) = delete;

  bool empty() const { return first_face_ < 0 && segments_.empty(); }

  // The closest points found last, and the parts they lie on: where the next search
  // starts, and what near_hints asks first (once a search has found them).
  struct Hints {
    TriangleTree::Point_and_primitive_id triangle{CGAL::ORIGIN, {}};
    SegmentTree::Point_and_primitive_id segment{CGAL::ORIGIN, {}};
    bool have_triangle = false, have_segment = false;
  };
  Hints first_hints() const {
    Hints h;
    if (first_face_ >= 0)
      h.triangle = {point(soup_.positions[soup_.triangles[first_face_][0]]), first_face_};
    if (!segments_.empty()) h.segment = {segments_.front().source(), segments_.begin()};
    return h;
  }

  // Whether the parts the last search found lie within sqrt(squared_radius) of p: then
  // so does the surface, without a search (neighbouring samples share their nearest part).
  bool near_hints(const Point3& p, const Hints& hints, double squared_radius) const {
    return (hints.have_triangle &&
            CGAL::squared_distance(p, triangle(hints.triangle.second)) <= squared_radius) ||
           (hints.have_segment &&
            CGAL::squared_distance(p, *hints.segment.second) <= squared_radius);
  }

  double squared_distance(const Point3& p, Hints& hints) const {
    double best = kInfinity;
    if (first_face_ >= 0) {
      hints.triangle = triangle_tree_.closest_point_and_primitive(p, hints.triangle);
      hints.have_triangle = true;
      best = CGAL::squared_distance(p, hints.triangle.first);
    }
    if (!segments_.empty()) {
      hints.segment = segment_tree_.closest_point_and_primitive(p, hints.segment);
      hints.have_segment = true;
      best = std::min(best, CGAL::squared_distance(p, hints.segment.first));
    }
    return best;
  }

 private:
  Kernel::Triangle_3 triangle(int32_t face) const {
    const Tri& t = soup_.triangles[face];
    return {point(soup_.positions[t[0]]), point(soup_.positions[t[1]]),
            point(soup_.positions[t[2]])};
  }

  const MeshSoup& soup_;
  int32_t first_face_ = -1;  // a face in the triangle tree, or -1 when it has none
  SegmentList segments_;
  TriangleTree triangle_tree_;
  SegmentTree segment_tree_;
};

// The largest distance from a sample of `from` to `to` (both non-empty).
double max_distance(const MeshSoup& from, const Surface& to, const HausdorffOptions& o) {
  Surface::Hints hints = to.first_hints();
  double worst = 0.0;
  // A sample within the worst distance so far of the part the last search found cannot
  // raise it: searched only when it is not (most samples, once the worst is known).
  for_each_sample(from, o.sample_spacing, o.vertices_only_below, [&](const Point3& p) {
    if (worst > 0 && to.near_hints(p, hints, worst)) return;
    worst = std::max(worst, to.squared_distance(p, hints));
  });
  return std::sqrt(worst);
}

}  // namespace

MeshSoup extract_group(const MeshSoup& soup, const std::string& group_name) {
  std::vector<char> wanted(soup.groups.size(), 0);
  int32_t first = kNone;
  for (size_t g = 0; g < soup.groups.size(); ++g) {
    if (soup.groups[g].name != group_name) continue;
    wanted[g] = 1;
    if (first == kNone) first = static_cast<int32_t>(g);
  }
  if (first == kNone) return {};
  std::vector<char> keep(soup.triangles.size(), 0);
  for (size_t f = 0; f < soup.triangles.size(); ++f)
    keep[f] = soup.face_group[f] != kNone && wanted[soup.face_group[f]];
  MeshSoup out = select_faces(soup, keep);
  out.groups = {soup.groups[first]};
  std::fill(out.face_group.begin(), out.face_group.end(), 0);
  return out;
}

double one_sided_hausdorff(const MeshSoup& a, const MeshSoup& b, const HausdorffOptions& options) {
  if (!has_finite_face(a)) return kInfinity;
  const Surface surface_b(b);
  if (surface_b.empty()) return kInfinity;
  return max_distance(a, surface_b, options);
}

double hausdorff_distance(const MeshSoup& a, const MeshSoup& b, const HausdorffOptions& options) {
  const Surface surface_a(a);
  const Surface surface_b(b);
  if (surface_a.empty() || surface_b.empty()) return kInfinity;
  return std::max(max_distance(a, surface_b, options), max_distance(b, surface_a, options));
}

}  // namespace semanticmesh::fusion
