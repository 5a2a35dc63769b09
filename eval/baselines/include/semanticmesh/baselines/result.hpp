#pragma once
// What one component did in a baseline (the peers the paper compares against, section
// 4.4): the benchmarks and `compare` count failures, they never hide them.

#include <cstddef>
#include <string>

#include "semanticmesh/fusion/outcome.hpp"

namespace semanticmesh::baselines {

// The outcome as the fusion's (fused or failed: a peer rejects nothing) and what the peer
// measured.
struct BaselineResult : fusion::Outcome {
  std::string id;                            // the placement's
  std::string component;                     // library name
  std::string group;                         // "<class>_<instance>" when fused
  double seconds = 0;                        // wall time of this fuse call, everything included
  size_t faces_before = 0, faces_after = 0;  // the building's (the current mesh's) faces
  // Boolean: faces of the result in the component's group. Voxel: 0 (faces are told
  // apart only when mesh() classifies them). "Fused" means the CSG succeeded; whether the
  // component came out intact (none of it buried in the building) is the caller's
  // measure, e.g. its group's area against the posed surface's.
  size_t component_faces = 0;
};

}  // namespace semanticmesh::baselines
