#pragma once
// One building's meshes, in district-local coordinates (internal to synth):
// - the photogrammetric mesh: walls sampled on a non-uniform grid with the façade kind's
//   noise, bulges and recesses, a roof, one texture atlas with darker openings where the
//   valid components go;
// - the reference: the noise-free surface with every valid component fused in exactly
//   (rim on the wall, vertex to vertex), grouped by semantic class and instance.

#include <vector>

#include "components_plan.hpp"
#include "layout.hpp"
#include "semanticmesh/core/component.hpp"
#include "semanticmesh/core/image.hpp"
#include "semanticmesh/core/mesh_soup.hpp"

namespace semanticmesh::synth::detail {

struct PhotoBuilding {
  MeshSoup mesh;  // one material, "<id>" with texture "<id>.jpg"
  ImageRgb texture;
};

PhotoBuilding make_photogrammetric(const BuildingPlan& plan,
                                   const std::vector<PlannedComponent>& comps, uint64_t seed);

// `library` holds the components by name ("window", "door", "balcony").
MeshSoup make_reference(const BuildingPlan& plan, const std::vector<PlannedComponent>& comps,
                        const std::vector<Component>& library);

// The exact (noise-free) façade point at wall coordinates (s, z) pushed `out` metres along
// the outward normal: what the reference is built from, and where placements lie.
Vec3 facade_point(const WallCurve& wall, double s, double z, double out = 0.0);

}  // namespace semanticmesh::synth::detail
