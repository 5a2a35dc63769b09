#pragma once
// Photo texture for a fused component (internal to fusion): the paper's components carry
// pseudo-textures, but each one sits where the photo already shows the real window, so
// every component corner takes the texture coordinate of the original surface at its
// place in the parameter plane u (its projection there, for parts set back from the rim
// or standing out of it), interpolated in the original triangle that holds it.
//
// Seams: the patch's faces are grouped into charts (faces joined across an edge whose
// two ends have the same texture coordinates and material on both sides). A component
// face takes the chart under its centroid; a corner that falls in another chart is
// extrapolated from the centroid's triangle instead, so no face spans two places of the
// atlas. CGAL-free: it works on the patch's local copy.

#include <array>
#include <string>
#include <vector>

#include "semanticmesh/core/vec.hpp"

namespace semanticmesh::fusion::detail {

struct SurfaceTexture {
  const std::vector<Tri>* triangles = nullptr;           // the patch faces (local ids)
  const std::vector<Vec2>* u = nullptr;                  // per patch vertex (NaN: none)
  const std::vector<std::array<Vec2, 3>>* uv = nullptr;  // per patch face corner
  const std::vector<int32_t>* material = nullptr;        // per patch face; kNone: untextured
};

struct PhotoTexture {
  std::vector<std::array<Vec2, 3>> uv;  // per component face corner
  std::vector<int32_t> material;        // per component face: the material under it
  size_t seam_corners = 0;              // corners extrapolated across a chart seam
  std::string problem;                  // non-empty: no photo texture, and why
};

// `vertex_u`: each component vertex in the parameter plane; `faces`: the component's faces.
PhotoTexture photo_texture(const SurfaceTexture& surface, const std::vector<Vec2>& vertex_u,
                           const std::vector<Tri>& faces);

}  // namespace semanticmesh::fusion::detail
