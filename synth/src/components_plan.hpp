#pragma once
// Where the components of one building go: windows per floor and bay, a door on the
// ground floor, balconies, and (on request) deliberately bad placements (internal).

#include <vector>

#include "layout.hpp"
#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/core/semantic.hpp"

namespace semanticmesh::synth::detail {

struct PlannedComponent {
  Placement exact;    // true pose (district-local centre); what the reference is built from
  Placement written;  // what placements.geojson says: pose noise, bad ones as they are
  SemanticClass semantic = SemanticClass::Window;
  int instance = 0;  // per building and class, from 1
  bool valid = true;
  int ring = 0, wall = 0;  // the wall it sits on
  double s = 0, z = 0;     // centre in wall coordinates (arc length, height)
};

struct StandardSize {
  double width, height;
};
StandardSize standard_size(SemanticClass c);  // window 1.2 x 1.4, door 1.1 x 2.2, balcony 2.4 x 1.2

std::vector<PlannedComponent> plan_components(const BuildingPlan& plan, uint64_t seed,
                                              double bad_fraction);

}  // namespace semanticmesh::synth::detail
