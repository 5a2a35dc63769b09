#pragma once
// `semanticmesh compare`'s harness: the method and its peers of the paper's
// section 4.4 run on one building, each from the same input, and measured by the same
// rules (docs/results.md states them):
//   intact   - the component fused and its group in the output is one closed-rim disk
//              (edge-connected, one border loop, V - E + F = 1, manifold) with at least
//              the library component's face count: none of it was lost;
//   alpha    - per component k(Q) x the mean triangle quality of the output faces whose
//              centroid lies within 1.5 x the rim's half-diagonal of its centre;
//   beta     - Hausdorff of the component's group against the same group of the
//              reference, and of the whole output against the whole reference; without
//              a reference (and always as beta_away) the output against the input away
//              from the components (both cut into pieces of at most 0.5 m, those whose
//              centroid lies beyond that radius plus a piece), both ways;
//   gamma    - output faces / (input faces + library faces of the fused components).
// Faces a method added only to close the building (Boolean and voxel need a volume) are
// left out of every measure.

#include <string>
#include <vector>

#include "semanticmesh/core/mesh_soup.hpp"
#include "semanticmesh/fusion/outcome.hpp"
#include "semanticmesh/pipeline/building_input.hpp"

namespace semanticmesh::eval {

struct MethodSpec {
  enum class Kind { Ours, Retriangulate, Planar, Voxel, Boolean };
  Kind kind = Kind::Ours;
  double voxel_size = 0;  // Voxel only, metres
  std::string label;      // "ours", "voxel 0.1 m", ... (CSV and tables)
  std::string slug;       // "ours", "voxel_0.1", ... (file names)
};

// "ours,voxel,boolean,retriangulate,planar" with the voxel sizes given: one spec per
// method, voxel once per size. Empty with `error` set when a name or a size is bad.
std::vector<MethodSpec> parse_methods(const std::string& methods, const std::string& voxel_sizes,
                                      std::string& error);

// The placements of the building (indices into BuildingInput::local), and the instance
// number of each, as fuse_building numbers them.
struct Selection {
  std::vector<size_t> placements;
  std::vector<int> instances;
};
Selection select_placements(const pipeline::BuildingInput& in, const std::string& building,
                            double max_distance);

// The method's outcome (status, failure, reason) and what every method measures alike.
struct ComponentOutcome : fusion::Outcome {
  std::string group;   // when fused
  std::string frames;  // our variants only
  double seconds = 0;
  bool shape_kept = true;  // our variants: the shape within FuseOptions::intact_share
};

struct MethodRun {
  MethodSpec spec;
  std::vector<ComponentOutcome> components;  // per selected placement
  MeshSoup out;              // the result, closing faces removed, surfaces grouped by normal
  double setup_seconds = 0;  // before the first component (closing, level set, exact mesh)
  std::string note;          // what the method had to do first (closing) or why it could not
  size_t closing_faces = 0;  // faces left out of the measures as the closing's
};

// The building closed for the baselines (filled once, shared by them).
struct Closing {
  bool done = false;
  std::string problem;  // empty when `soup` is closed
  MeshSoup soup;        // the input plus its hole fillings (group "closing")
  size_t holes = 0, holes_filled = 0, faces_added = 0;
  double seconds = 0;
};

MethodRun run_method(const MethodSpec& spec, const pipeline::BuildingInput& in,
                     const Selection& selection, Closing& closing);

struct ComponentMetrics {
  bool intact = false;
  size_t group_faces = 0;
  double near_quality = 0;  // mean quality of the output around the component
  double alpha = 0;
  double beta = -1;  // < 0: not measured (not fused, or no reference group)
};

struct MethodMetrics {
  std::vector<ComponentMetrics> components;
  size_t placements = 0, fused = 0, rejected = 0, failed = 0, intact = 0;
  double success_rate = 0, alpha = 0;
  size_t beta_measured = 0;
  double beta_component_mean = -1, beta_component_max = -1;
  double beta_building = -1;  // against the reference; < 0 without one
  double beta_away = -1;      // against the input away from the components
  double gamma = 0;
  size_t faces_out = 0;
  double quality_mean = 0, quality_min = 0;
  size_t slivers = 0;
  // Faces around the components (centroid within the radius of alpha), and of those the
  // surface's (no component group) and the components' own.
  double near_quality_mean = 0, near_quality_min = 0;
  size_t near_faces = 0, near_slivers = 0;
  double surface_quality_mean = 0;
  size_t surface_faces = 0, surface_slivers = 0, component_slivers = 0;
  double seconds_per_component = 0, seconds_total = 0;
};

MethodMetrics measure(const MethodRun& run, const pipeline::BuildingInput& in,
                      const Selection& selection);

}  // namespace semanticmesh::eval
