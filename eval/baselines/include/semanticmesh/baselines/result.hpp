#pragma once
// What one component did in a baseline (the peers the paper compares against, section
// 4.4): the benchmarks and `compare` count failures, they never hide them.

#include <cstddef>
#include <string>

namespace semanticmesh::baselines {

struct BaselineResult {
  enum class Status { Fused, Failed };
  std::string id;         // the placement's
  std::string component;  // library name
  Status status = Status::Failed;
  std::string reason;                        // why it failed; empty when fused
  std::string group;                         // "<class>_<instance>" when fused
  double seconds = 0;                        // wall time of this fuse call, everything included
  size_t faces_before = 0, faces_after = 0;  // the building's (the current mesh's) faces
  // Boolean: faces of the result in the component's group. Voxel: 0 (faces are told
  // apart only when mesh() classifies them). "Fused" means the CSG succeeded; whether the
  // component came out intact (none of it buried in the building) is the caller's
  // measure, e.g. its group's area against the posed surface's.
  size_t component_faces = 0;
};

const char* status_name(BaselineResult::Status s);  // "fused", "failed"

}  // namespace semanticmesh::baselines
