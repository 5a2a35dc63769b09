#pragma once
// Step 5 (end): the component's rim split where ∂q met the patch's edges, so the
// component's rim and the strip's match vertex to vertex (internal to fusion; CGAL-free).

#include <map>
#include <string>
#include <vector>

#include "embed.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::fusion::detail {

struct SplitComponent {
  MeshSoup posed;                       // the posed component, with the split points added
  std::vector<Tri> faces;               // its faces after the split
  std::vector<int32_t> face_source;     // the library face each one comes from
  std::vector<int32_t> rim_ids;         // the component vertex of each embedded rim vertex
  std::map<int32_t, double> rim_place;  // rim points moved or inserted -> their place on ∂Q
};

// `posed`: the library component in the mesh frame; `rim`: its rim loop (vertex ids);
// `emb`: the embedding of that rim. A face with one split rim edge is re-triangulated with
// its unsplit neighbour (the other half of a band's quad) by a zipper when `zip_bands`,
// else fanned from its corner opposite that edge. No problem, or why the split cannot be
// made.
Problem split_component_rim(const MeshSoup& posed, const std::vector<int32_t>& rim,
                            const Embedding& emb, SplitComponent& out, bool zip_bands = true);

}  // namespace semanticmesh::fusion::detail
