#pragma once
// A closed box building of a chosen size at photogrammetric density, with a regular grid
// of window placements on its walls: the benchmarks' input for "cost per component
// against building size" (same façade kind, same component, only the size changes) and a
// closed solid the Boolean and voxel peers can work on. Deterministic for a given seed.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/core/placement.hpp"

namespace semanticmesh::synth {

struct FacadeBlockOptions {
  size_t faces = 100000;      // about this many triangles (a cube: 12 n² for n cells a side)
  double cell = 0.35;         // grid spacing on every side, metres
  double noise = 0.01;        // RMS offset of inner vertices along the side's normal, metres
  double jitter = 0.25;       // in-plane jitter of inner vertices, as a share of the cell
  double bay = 2.5;           // window spacing along a wall, metres
  double floor_height = 3.0;  // window spacing up a wall, metres
  double margin = 1.0;        // no window closer than this to a corner, the roof or the ground
  uint64_t seed = 1;
};

struct FacadeBlock {
  MeshSoup mesh;  // four walls, a flat roof and a floor on one grid: closed, outward
  // One "window" (the default library's, standard size) per bay and floor on every wall,
  // in mesh coordinates, floor by floor walking round the building.
  std::vector<Placement> placements;
  double side = 0;  // the cube's edge, metres; it stands on z = 0 centred on x = y = 0
};

FacadeBlock make_facade_block(const FacadeBlockOptions& options);

}  // namespace semanticmesh::synth
