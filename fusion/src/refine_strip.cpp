#include <CGAL/Delaunay_mesh_criteria_2.h>
#include <CGAL/Mesh_2/Refine_edges.h>
#include <CGAL/Mesh_2/Refine_edges_visitor.h>
#include <CGAL/Mesh_2/Refine_faces.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "plane2d.hpp"
#include "strip_cdt.hpp"

namespace semanticmesh::fusion::detail {
namespace {

using Vh = Cdt::Vertex_handle;

// Step 7 refines the strip with CGAL's Delaunay mesher (Mesh_2), but the rim and the
// region's outline must not be split: the rim is matched to the component vertex to
// vertex, and the outline is shared with faces that stay. Mesh_2 has no per-edge switch,
// so its conformity test is replaced by one that calls those edges conforming, and its
// edge level drops any point that would encroach on them. CGAL default-constructs the
// test, so the set of fixed edges reaches it through this thread-local pointer.
using EdgeKey = std::pair<const void*, const void*>;
thread_local const std::set<EdgeKey>* t_fixed_edges = nullptr;

EdgeKey edge_key(const Vh& a, const Vh& b) {
  const void* x = &*a;
  const void* y = &*b;
  return x < y ? EdgeKey{x, y} : EdgeKey{y, x};
}

bool is_fixed(const Vh& a, const Vh& b) {
  return t_fixed_edges != nullptr && t_fixed_edges->count(edge_key(a, b)) > 0;
}

using Gabriel = CGAL::Mesh_2::Is_locally_conforming_Gabriel<Cdt>;

// The strip's angle bound. Above CGAL's 20.7 degrees Ruppert's refinement need not end,
// but ours is capped (and budgeted) anyway, and the bound orders the worst first.
constexpr double kMinAngleRad = 30 * std::numbers::pi / 180;

// Only a point the refinement is about to insert can make a free edge split: the input's
// own obtuse triangles (common in photogrammetry) would otherwise set off a cascade of
// splits all over the region. Fixed edges never split.
struct EncroachedOnlyByNewPoints {
  bool operator()(const Cdt&, const Cdt::Face_handle&, int) const { return true; }
  bool operator()(const Cdt&, const Vh&, const Vh&) const { return true; }
  bool operator()(const Cdt& tr, const Cdt::Face_handle& fh, int i, const K::Point_2& p) const {
    return is_fixed(fh->vertex(Cdt::cw(i)), fh->vertex(Cdt::ccw(i))) || Gabriel()(tr, fh, i, p);
  }
  bool operator()(const Cdt& tr, const Vh& a, const Vh& b, const K::Point_2& p) const {
    return is_fixed(a, b) || Gabriel()(tr, a, b, p);
  }
};

// The angle bound of CGAL's criteria, applied only to triangles whose shortest edge is
// at least `min_edge`: smaller features (a rim vertex near a patch vertex) are the
// collapse step's business, and refining them would only pile up tiny triangles.
class StripCriteria : public CGAL::Delaunay_mesh_criteria_2<Cdt> {
  using Base = CGAL::Delaunay_mesh_criteria_2<Cdt>;
  double min_edge2_;

 public:
  StripCriteria(double aspect_bound, double min_edge)
      : Base(aspect_bound), min_edge2_(min_edge * min_edge) {}

  class Is_bad : public Base::Is_bad {
    double min_edge2_;

   public:
    Is_bad(const Base::Is_bad& base, double min_edge2)
        : Base::Is_bad(base), min_edge2_(min_edge2) {}
    using Base::Is_bad::operator();
    CGAL::Mesh_2::Face_badness operator()(const Cdt::Face_handle& fh, Quality& q) const {
      const CGAL::Mesh_2::Face_badness badness = Base::Is_bad::operator()(fh, q);
      if (badness == CGAL::Mesh_2::NOT_BAD) return badness;
      double shortest = 1e300;
      for (int i = 0; i < 3; ++i) {
        const Vec2 a = to_vec2(fh->vertex(i)->point()),
                   b = to_vec2(fh->vertex((i + 1) % 3)->point());
        shortest =
            std::min(shortest, (a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]));
      }
      return shortest < min_edge2_ ? CGAL::Mesh_2::NOT_BAD : badness;
    }
  };
  Is_bad is_bad_object() const { return Is_bad(Base::is_bad_object(), min_edge2_); }
};

class FreeEdgesBase : public CGAL::Mesh_2::Refine_edges_base<Cdt, EncroachedOnlyByNewPoints> {
  using Super = CGAL::Mesh_2::Refine_edges_base<Cdt, EncroachedOnlyByNewPoints>;

 public:
  using Zone = CGAL::Triangulation_mesher_level_traits_2<Cdt>::Zone;
  explicit FreeEdgesBase(Cdt& tr) : Super(tr) {}

  // A face's refinement point is dropped when it falls outside the strip or on a fixed
  // edge's diametral circle; encroached free edges are split first, as usual.
  CGAL::Mesher_level_conflict_status test_point_conflict_from_superior_impl(const K::Point_2& p,
                                                                            Zone& zone) {
    if (zone.locate_type != Cdt::FACE || !zone.fh->is_in_domain())
      return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
    // Mesh_2 grows the conflict zone from the bad face and assumes the point lies in it,
    // which only Gabriel-conforming edges guarantee. Here the point may hide behind a
    // constrained edge: split that edge if it is free, else give the point up.
    if (std::find(zone.faces.begin(), zone.faces.end(), zone.fh) == zone.faces.end()) {
      const Cdt::Face_handle parent = zone.parent_face;
      const K::Point_2 from = CGAL::centroid(parent->vertex(0)->point(), parent->vertex(1)->point(),
                                             parent->vertex(2)->point());
      const K::Segment_2 path(from, p);
      for (const auto& [fh, i] : zone.boundary_edges) {
        const Vh a = fh->vertex(Cdt::cw(i)), b = fh->vertex(Cdt::ccw(i));
        if (fh->is_constrained(i) && !is_fixed(a, b) &&
            CGAL::do_intersect(path, K::Segment_2(a->point(), b->point()))) {
          this->add_constrained_edge_to_be_conformed(Cdt::Edge(fh, i));
          return CGAL::CONFLICT_BUT_ELEMENT_CAN_BE_RECONSIDERED;
        }
      }
      return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
    }
    for (const auto& [fh, i] : zone.boundary_edges) {
      if (fh->is_constrained(i) && is_fixed(fh->vertex(Cdt::cw(i)), fh->vertex(Cdt::ccw(i))) &&
          !Gabriel()(this->tr, fh, i, p))
        return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
    }
    // A point (all but) on a vertex it would connect to makes degenerate triangles.
    const Vec2 q = to_vec2(p);
    for (const Cdt::Face_handle& f : zone.faces) {
      for (int k = 0; k < 3; ++k) {
        const Vec2 v = to_vec2(f->vertex(k)->point());
        if (std::hypot(v[0] - q[0], v[1] - q[1]) < 1e-9)
          return CGAL::CONFLICT_AND_ELEMENT_SHOULD_BE_DROPPED;
      }
    }
    return Super::test_point_conflict_from_superior_impl(p, zone);
  }
};

using EdgesLevel = CGAL::Mesh_2::Refine_edges<Cdt, EncroachedOnlyByNewPoints, FreeEdgesBase>;

// Off-centres (Üngör 2004) instead of circumcentres: the new point sits on the bisector of
// the bad triangle's shortest edge, where the triangle it makes with that edge just meets
// the angle bound, or at the circumcentre if that is nearer. A fan of slivers from a far corner
// onto the fixed rim has its circumcentres beyond the rim (dropped); its off-centres lie inside,
// and they grade the strip with fewer points, which keeps gamma down.
class OffCentreFacesBase : public CGAL::Mesh_2::Refine_faces_base<Cdt, StripCriteria, EdgesLevel> {
  using Super = CGAL::Mesh_2::Refine_faces_base<Cdt, StripCriteria, EdgesLevel>;

 public:
  using Super::Super;
  K::Point_2 refinement_point_impl(const Cdt::Face_handle& f) const {
    const K::Point_2 centre = this->triangulation_ref_impl().circumcenter(f);
    int shortest = 0;
    double shortest_len = 1e300;
    for (int i = 0; i < 3; ++i) {  // the edge opposite vertex i
      const Vec2 a = to_vec2(f->vertex(Cdt::cw(i))->point());
      const Vec2 b = to_vec2(f->vertex(Cdt::ccw(i))->point());
      const double len = std::hypot(b[0] - a[0], b[1] - a[1]);
      if (len < shortest_len) {
        shortest_len = len;
        shortest = i;
      }
    }
    const Vec2 a = to_vec2(f->vertex(Cdt::cw(shortest))->point());
    const Vec2 b = to_vec2(f->vertex(Cdt::ccw(shortest))->point());
    const Vec2 mid{(a[0] + b[0]) / 2, (a[1] + b[1]) / 2};
    const Vec2 c = to_vec2(centre);
    const double to_centre = std::hypot(c[0] - mid[0], c[1] - mid[1]);
    // A quarter more than the bound at the new apex, so the triangle made there passes
    // the test despite rounding (else the same point comes back again and again).
    const double off = 0.5 * shortest_len / std::tan(0.5 * 1.25 * kMinAngleRad);
    if (to_centre <= off) return centre;
    const double t = off / to_centre;
    return {mid[0] + t * (c[0] - mid[0]), mid[1] + t * (c[1] - mid[1])};
  }
};

using FacesLevel = CGAL::Mesh_2::Refine_faces<Cdt, StripCriteria, EdgesLevel, OffCentreFacesBase>;

}  // namespace

// Delaunay refinement of the strip towards a 30-degree angle bound, worst triangle first.
// Free constrained edges - the patch edges inside the region - are split where a new
// point encroaches them, so every new vertex still lies in an original triangle (or on
// an edge two of them share) and the surface and its texture keep their exact shape.
// The rim and the outline stay whole; near them the bound cannot always be met.
size_t mark_strip_faces(Cdt& cdt, const StripTest& in_strip) {
  size_t marked = 0;
  for (Cdt::All_faces_iterator f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) {
    const bool in = !cdt.is_infinite(f) && in_strip(f);
    f->set_in_domain(in);
    marked += in ? 1 : 0;
  }
  return marked;
}

void refine_strip(Cdt& cdt, const std::vector<Vec2>& rim, const std::vector<Segment>& outline,
                  double min_edge, size_t region_faces, size_t max_added_faces,
                  const StripTest& in_strip) {
  std::set<EdgeKey> fixed;
  // The outline's segments bucketed: each constrained edge asks only those near it.
  double outline_length = 0;
  for (const auto& [sa, sb] : outline)
    outline_length += std::hypot(sb[0] - sa[0], sb[1] - sa[1]);
  Grid2 outline_grid(
      outline.empty() ? 1.0 : std::max(outline_length / static_cast<double>(outline.size()), 1e-9));
  for (size_t k = 0; k < outline.size(); ++k) {
    const auto& [sa, sb] = outline[k];
    outline_grid.insert(static_cast<int32_t>(k), {std::min(sa[0], sb[0]), std::min(sa[1], sb[1])},
                        {std::max(sa[0], sb[0]), std::max(sa[1], sb[1])});
  }
  for (Cdt::Finite_edges_iterator it = cdt.finite_edges_begin(); it != cdt.finite_edges_end();
       ++it) {
    const auto& [fh, i] = *it;
    if (!fh->is_constrained(i)) continue;
    const Vh a = fh->vertex(Cdt::cw(i)), b = fh->vertex(Cdt::ccw(i));
    const Vec2 pa = to_vec2(a->point()), pb = to_vec2(b->point());
    const Vec2 mid{(pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2};
    const double len = std::hypot(pa[0] - pb[0], pa[1] - pb[1]);
    const double tolerance = 1e-9 * std::max(1.0, len);
    bool on_outline = false;
    for (const int32_t k : outline_grid.query({mid[0] - tolerance, mid[1] - tolerance},
                                              {mid[0] + tolerance, mid[1] + tolerance})) {
      const auto& [sa, sb] = outline[k];
      on_outline = on_outline || segment_distance(mid, sa, sb) <= tolerance;
    }
    if (on_outline || rim_parameter(rim, mid) >= 0) fixed.insert(edge_key(a, b));
  }
  const size_t strip_faces = mark_strip_faces(cdt, in_strip);
  std::set<Vh> before;
  for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
       v != cdt.finite_vertices_end(); ++v)
    before.insert(v);

  t_fixed_edges = &fixed;
  {
    CGAL::Null_mesher_level null_level;
    CGAL::Null_mesh_visitor null_visitor;
    StripCriteria criteria(std::pow(std::sin(kMinAngleRad), 2), min_edge);
    EdgesLevel edges(cdt, null_level);
    FacesLevel faces(cdt, criteria, edges);
    CGAL::Mesh_2::Refine_edges_visitor_from_faces<FacesLevel> visitor(faces, edges, null_visitor);
    faces.scan_triangulation();
    // Worst triangles first (Mesh_2's queue is ordered by quality), and each new vertex
    // adds two faces: stop when the strip has used its share of faces.
    const size_t used = strip_faces > region_faces ? strip_faces - region_faces : 0;
    const size_t vertex_budget = max_added_faces > used ? (max_added_faces - used) / 2 : 0;
    const size_t vertex_cap = before.size() + vertex_budget;
    const size_t step_cap = 4 * before.size() + 100;  // small input angles must not loop
    for (size_t step = 0;
         step < step_cap && cdt.number_of_vertices() < vertex_cap && !faces.is_algorithm_done();
         ++step)
      faces.one_step(visitor);
  }
  t_fixed_edges = nullptr;

  for (Cdt::Finite_vertices_iterator v = cdt.finite_vertices_begin();
       v != cdt.finite_vertices_end(); ++v) {
    if (!before.count(v)) v->info().steiner = true;
  }
}

}  // namespace semanticmesh::fusion::detail
