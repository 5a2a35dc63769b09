#pragma once
// What the Boolean and the voxel fuser share in fuse() (internal to baselines): one try at
// a placement, and the solids it combines with the building.

#include <map>
#include <string>

#include "semanticmesh/baselines/result.hpp"
#include "semanticmesh/baselines/solid.hpp"
#include "semanticmesh/core/stopwatch.hpp"

namespace semanticmesh::baselines {

// One peer's try at a placement (BooleanFuser and VoxelFuser::fuse): its result so far,
// timed from construction; fail() and fused() stamp the time.
class BaselineTry {
 public:
  BaselineTry(const Placement& placement, size_t faces);
  BaselineResult& result() { return r_; }
  BaselineResult fail(fusion::Problem why);
  // Fused (as result().group) into a building now of `faces` faces.
  void fused(size_t faces);

 private:
  BaselineResult r_;
  Clock::time_point start_;
};

// What a peer fuses for `placement`: the posed solids of its component; or why not - the
// peer's own `setup` problem (its building could not be made a volume), a component the
// library lacks, a pose that cannot be made.
// `component` is set to the library's component when it is there.
fusion::Attempt<PosedSolids> solids_for(const fusion::Problem& setup,
                                        const std::map<std::string, Component>& library,
                                        const Placement& placement, const SolidOptions& options,
                                        const Component*& component);

}  // namespace semanticmesh::baselines
