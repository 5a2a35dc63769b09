#pragma once
// One wall of a `photogrammetric` façade (internal to synth), made the way multi-view
// stereo meshes fail (the refined Sceaux mesh shows each of these): 2-5 cm triangles
// around every component next to metre-sized ones elsewhere; windows and doors recessed
// 0.1-0.4 m with sloped, blurred reveals; holes in the recess bottom where the glass was
// not reconstructed; spikes; small floating fragments in front of the wall and inside
// recesses; bulges, as on noisy façades.

#include <vector>

#include "components_plan.hpp"
#include "layout.hpp"
#include "random.hpp"
#include "semanticmesh/core/mesh_soup.hpp"
#include "texture_atlas.hpp"

namespace semanticmesh::synth::detail {

struct WallRow {
  std::vector<int32_t> ids;  // vertex ids, in s order
  std::vector<double> s;
};

// Appends wall `w` of ring `r` to `m` (material 0, texture coordinates from the atlas).
// Its left and right sides have the vertices at `z_breaks` (shared with the neighbouring
// walls); returns its top row, where the roof attaches.
WallRow add_photogrammetric_wall(MeshSoup& m, const BuildingPlan& plan, int r, int w,
                                 const std::vector<double>& z_breaks,
                                 const std::vector<PlannedComponent>& comps,
                                 const TextureAtlas& atlas, Rng& rng);

}  // namespace semanticmesh::synth::detail
