#pragma once
// The façade kinds of the synthetic district: how each building's photogrammetric mesh is
// made (the README's synth section describes them). `SynthOptions::facade_kinds` says
// which a district may use; `--facade-kinds` parses into it.

#include <string_view>
#include <vector>

#include "semanticmesh/core/diagnostics.hpp"

namespace semanticmesh::synth {

enum class FacadeKind { Planar, Curved, Noisy, Photogrammetric };

inline constexpr FacadeKind kAllFacadeKinds[] = {FacadeKind::Planar, FacadeKind::Curved,
                                                 FacadeKind::Noisy, FacadeKind::Photogrammetric};

const char* facade_kind_name(FacadeKind k);  // "planar", "curved", "noisy", "photogrammetric"

// A comma-separated list of kind names ("planar,photogrammetric"); an unknown or missing
// name is an error that lists the valid ones. Repeats are kept once, in the list's order.
Result<std::vector<FacadeKind>> parse_facade_kinds(std::string_view list);

}  // namespace semanticmesh::synth
