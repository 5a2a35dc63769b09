#pragma once
// What became of one placement, in every method and every report: its status, the kind of
// reason it was not fused (a Failure, for callers and tests to test, and the reports'
// "failure"), and the reason's message (the reports' "reason", for a person to read).
// CGAL-free. Thread safety: plain values. The kinds' names: option_names.hpp; what each
// one covers: docs/formats.md, "Why a placement was not fused".

#include <optional>
#include <string>
#include <utility>

namespace semanticmesh::fusion {

// The kinds of reasons, in the order a placement meets them: the placement and its
// library component, where it meets the wall, the patch, the deformation and the
// validation, the peers of `compare` (eval/baselines), then the district job's reasons
// for placements it did not try. Each has a name in option_names.cpp's table, in this
// order, and a line in docs/formats.md.
enum class Failure {
  None,  // fused
  // The placement and the library.
  UnknownComponent,  // not in the library
  NoSingleRim,       // the library component has no single rim loop
  BadPose,           // a non-finite number, a zero normal or up vector, up along the normal
  AbsurdSize,        // placement size / library size outside FuseOptions' scales
  // Where it meets the wall (Fuser's locate).
  OffTheFacade,           // no surface near the centre, or none around the rim
  RimOffTheSurface,       // a bent component's rim, off the surface
  OverlapsAComponent,     // a component fused before lies there
  RimWithoutExtent,       // the rim has no extent on the wall
  NormalIntoTheBuilding,  // the wall under the rim faces the other way
  NormalOffTheWall,       // the placement's normal, too far off the wall's
  CrossesASharpEdge,      // a flat component's rim across a roof edge or a corner
  NoSurfaceBeyondTheRim,  // the surface under the component ends inside its rim
  // The patch, its parameterization, the rim embedded in it.
  PatchHasAHandle,
  ParameterizationOverlaps,  // folds over or overlaps itself in u
  RimLeavesThePatch,
  RimVertexLost,  // a rim vertex lost in the embedding
  // The deformation, the stitch, the validation.
  DeformationFailed,
  NonManifoldResult,  // the mesh refused a face; a peer's Boolean would not be a 2-manifold
  OpensABorder,       // the fused patch would open a new border edge
  IntersectsTheMesh,  // the fused patch intersects itself or the surface around it
  CutsTheBuilding,    // the component cuts the surface or a component elsewhere
  InternalError,      // an exception, contained: the component (or building) rolled back
  // The peers (eval/baselines).
  BadOptions,
  BuildingNotAVolume,  // the building does not bound a volume
  SolidNotAVolume,     // the component's closed solid or its cut prism does not
  RimNotSimple,        // the component's rim is not a simple polygon
  BaselineThrew,       // the peer's library (CGAL's Boolean, OpenVDB) threw
  // Placements the district job did not try.
  IncompleteBuilding,  // a tile under the building lost geometry
  TooLarge,            // the building has more faces than --max-building-faces
  BuildingNotManifold,
  NotTried,
  TileUnreadable,        // the building lies on a tile that could not be read
  NoFacesOfTheBuilding,  // the tile set has no faces of the building
  OnNoFootprint,         // no footprint holds it, or none has its building id
  FootprintLeftOut,      // its footprint was left out of the footprints file
  UnreadablePlacement,   // its feature in the placements file is unusable
  BuildingNotWritten,
};

// Why a step found no way on: the kind and the message. No failure, no problem.
struct Problem {
  Failure failure = Failure::None;
  std::string message;

  explicit operator bool() const { return failure != Failure::None; }
};

// One placement's outcome; ComponentResult (fuse_options.hpp), baselines::BaselineResult and
// eval::ComponentOutcome add what each method measures.
struct Outcome {
  enum class Status { Fused, Rejected, Failed };
  Status status = Status::Failed;
  Failure failure = Failure::None;  // the kind of `reason`; None when fused
  std::string reason;               // why it was rejected or failed; empty when fused

  // Not fused, for `problem`.
  void set(Status s, Problem problem) {
    status = s;
    failure = problem.failure;
    reason = std::move(problem.message);
  }
};

// "fused", "rejected", "failed" (with the other names, in option_names.cpp).
const char* status_name(Outcome::Status s);

// A placement whose component is not in the library, as every method says it.
inline Problem unknown_component(const std::string& component) {
  return {Failure::UnknownComponent, "unknown component '" + component + "' (not in the library)"};
}

// A value, or the problem that left none.
template <class T>
struct Attempt {
  std::optional<T> value;
  Problem problem;

  static Attempt failed(Failure failure, std::string message) {
    return {std::nullopt, {failure, std::move(message)}};
  }
  static Attempt failed(Problem problem) { return {std::nullopt, std::move(problem)}; }
  explicit operator bool() const { return value.has_value(); }
  T& operator*() { return *value; }
  const T& operator*() const { return *value; }
  T* operator->() { return &*value; }
  const T* operator->() const { return &*value; }
};

}  // namespace semanticmesh::fusion
