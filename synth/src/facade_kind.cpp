#include "semanticmesh/synth/facade_kind.hpp"

#include <algorithm>
#include <string>

#include "semanticmesh/core/text.hpp"

namespace semanticmesh::synth {

const char* facade_kind_name(FacadeKind k) {
  switch (k) {
    case FacadeKind::Planar:
      return "planar";
    case FacadeKind::Curved:
      return "curved";
    case FacadeKind::Noisy:
      return "noisy";
    case FacadeKind::Photogrammetric:
      return "photogrammetric";
  }
  return "";
}

Result<std::vector<FacadeKind>> parse_facade_kinds(std::string_view list) {
  std::string valid;
  for (FacadeKind k : kAllFacadeKinds)
    valid += std::string(valid.empty() ? "" : ", ") + facade_kind_name(k);
  Diagnostics d;
  std::vector<FacadeKind> kinds;
  for (std::string_view name : split(list, ",")) {
    const std::string_view trimmed = trim(name);
    const auto* found = std::find_if(std::begin(kAllFacadeKinds), std::end(kAllFacadeKinds),
                                     [&](FacadeKind k) { return trimmed == facade_kind_name(k); });
    if (found == std::end(kAllFacadeKinds)) {
      d.error("", 0,
              "--facade-kinds: unknown kind '" + std::string(trimmed) + "' (valid: " + valid + ")");
    } else if (std::find(kinds.begin(), kinds.end(), *found) == kinds.end()) {
      kinds.push_back(*found);
    }
  }
  if (kinds.empty() && !d.has_errors())
    d.error("", 0, "--facade-kinds: name at least one kind (valid: " + valid + ")");
  return make_result(std::move(kinds), std::move(d));
}

}  // namespace semanticmesh::synth
