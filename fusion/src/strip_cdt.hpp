#pragma once
// The constrained triangulation of the strip (internal to fusion; CGAL stays out of the
// public headers): step 5 cuts the rim into it, step 7 refines it.

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Delaunay_mesh_face_base_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <functional>
#include <utility>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion::detail {

// Exact constructions: the refinement's split points then lie exactly on their edges,
// which Mesh_2 relies on (with rounded ones it meets flat triangles it cannot handle).
// The rim's crossings with patch edges are computed before, in doubles (embed.cpp says
// why); the CDT only constructs where constraints it was not told of cross.
using K = CGAL::Exact_predicates_exact_constructions_kernel;
struct VInfo {
  int32_t id = kNone;    // patch-local vertex, or kNone for a vertex the embedding made
  int32_t rim = kNone;   // index of the ∂q vertex it is, if any
  bool steiner = false;  // a vertex step 7's refinement added inside the strip
};
using Vb = CGAL::Triangulation_vertex_base_with_info_2<VInfo, K>;
using Fb = CGAL::Delaunay_mesh_face_base_2<K, CGAL::Constrained_triangulation_face_base_2<K>>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Exact_predicates_tag: crossing constraints (rim edges over patch edges) are split at
// their intersection, which is how the "intersection points" of the method arise.
using Cdt = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

inline Vec2 to_vec2(const K::Point_2& p) {
  return {CGAL::to_double(p.x()), CGAL::to_double(p.y())};
}

using Segment = std::pair<Vec2, Vec2>;

// Whether a finite face of the CDT is strip.
using StripTest = std::function<bool(const Cdt::Face_handle&)>;

// Marks each finite face of `cdt` as in the domain when `in_strip` accepts it
// (infinite faces never are); returns how many are.
size_t mark_strip_faces(Cdt& cdt, const StripTest& in_strip);

// Step 7, the remeshing half: refines the faces of `cdt` that `in_strip` accepts and marks the
// vertices it adds `steiner`. The rim (`rim`) and the region's `outline` are never split; triangles
// with an edge shorter than `min_edge` are left to the collapse step; at most `max_added_faces`
// more faces than `region_faces` result.
void refine_strip(Cdt& cdt, const std::vector<Vec2>& rim, const std::vector<Segment>& outline,
                  double min_edge, size_t region_faces, size_t max_added_faces,
                  const StripTest& in_strip);

}  // namespace semanticmesh::fusion::detail
