#pragma once
// Step 5: boundary embedding (internal to fusion). The component's rim ∂q, drawn in the
// patch's parameter plane u, is inserted by a 2D constrained Delaunay triangulation that
// keeps every edge of the patch triangles it touches, so each new triangle lies inside
// one original triangle; new vertices get their 3D position and texture coordinates by
// barycentric interpolation there. Triangles inside ∂q are dropped. Step 7 then refines
// the strip - the touched faces and their neighbours across an edge - by Delaunay
// refinement inside the original triangles; faces farther out are left alone entirely.

#include <functional>
#include <string>
#include <vector>

#include "semanticmesh/fusion/outcome.hpp"
#include "semanticmesh/fusion/parameterize.hpp"

namespace semanticmesh::fusion::detail {

struct Embedding {
  std::vector<Vec3> positions;                // vertices of the new strip
  std::vector<Vec2> plane;                    // the same vertices in the parameter plane u
  std::vector<int32_t> original;              // patch-local vertex id, or kNone for new vertices
  std::vector<Tri> strip;                     // kept triangles, oriented as the patch
  std::vector<int32_t> strip_face;            // patch-local face each kept triangle lies in
  std::vector<std::array<Vec2, 3>> strip_uv;  // per corner
  std::vector<int32_t> replaced_faces;        // patch-local faces the strip replaces
  std::vector<int32_t> touched_faces;         // those of them the rim crosses or holds a rim point
  // Patch-local faces inside ∂q that the rim does not touch: under the component, so
  // removed as they are (folded, turned any way); they are not in the strip's CDT.
  std::vector<int32_t> inside_faces;
  std::vector<int32_t> rim;       // strip vertices along ∂q, in ∂q's order
  std::vector<double> rim_param;  // k + t: on ∂q's edge k at fraction t
  std::vector<int32_t> rim_face;  // patch-local face each rim vertex lies in (for normals)
  // Per vertex k of ∂q as given: where on it (k + t) the vertex ended after sliding away
  // from near-crossings, and which entry of `rim` stands for it (kNone: merged away).
  std::vector<double> rim_vertex_place;
  std::vector<int32_t> rim_vertex_entry;
  Problem problem;  // set: the rim cannot be embedded, and why
};

// How the strip is triangulated. KeepOriginalEdges: the method (above). Retriangulate:
// the ablation `compare` measures as the commercial tool's way - every patch face that
// holds no component and does not fold in u is replaced by a constrained Delaunay
// triangulation of the patch's vertices and the rim, whose only constraints are the rim
// and the replaced region's outline: the original interior edges are lost; no step 7.
enum class EmbedMode { KeepOriginalEdges, Retriangulate };

// `u`: parameter coordinates of the patch vertices; `face_uv`: texture coordinates per
// face corner; `rim`: ∂q, a simple polygon, counter-clockwise; `remeshable`: whether
// step 7 may re-triangulate a patch face the rim does not touch (asked only of the
// touched faces' neighbours);
// `max_added_faces`: how many more faces than it replaces the strip may have at most
// (step 7's refinement stops there, which bounds gamma); `holds_component`: per patch
// face (Retriangulate only; empty: none does); `corners`: per rim vertex, whether it is a
// corner of the component's rim that must not slide along the rim, though its two rim
// edges are collinear in u (a bent rim's apex over an edge; empty: none is).
Embedding embed_rim(const PatchGeometry& patch, const std::vector<Vec2>& u,
                    const std::vector<std::array<Vec2, 3>>& face_uv, const std::vector<Vec2>& rim,
                    const std::function<bool(int32_t face)>& remeshable, size_t max_added_faces,
                    EmbedMode mode = EmbedMode::KeepOriginalEdges,
                    const std::vector<bool>& holds_component = {},
                    const std::vector<bool>& corners = {});

}  // namespace semanticmesh::fusion::detail
