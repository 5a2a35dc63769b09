#pragma once
// The default component library: window (frame and recessed glass), door, balcony
// (a slab box with a front frame) and cornice (a band bent over a right-angled edge, its
// rim on both faces), made by code in the component frame of core/component.hpp, each an
// open mesh whose only boundary loop is its rim.

#include <vector>

#include "semanticmesh/core/component.hpp"

namespace semanticmesh::synth {

std::vector<Component> default_component_library();

}  // namespace semanticmesh::synth
