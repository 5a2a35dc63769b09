#pragma once
// One fused (or refused) placement as the reports of `fuse` and `run` list it (internal to
// pipeline): the fields both share; each adds its own (timings, index, beta).

#include <nlohmann/json.hpp>

#include "semanticmesh/core/placement.hpp"
#include "semanticmesh/fusion/fuse_options.hpp"
#include "semanticmesh/fusion/option_names.hpp"

namespace semanticmesh::pipeline {

inline nlohmann::ordered_json component_fields(const fusion::ComponentResult& r,
                                               const Placement& p) {
  const bool fused = r.status == fusion::ComponentResult::Status::Fused;
  nlohmann::ordered_json j = {{"id", p.id},
                              {"component", p.component},
                              {"status", fusion::status_name(r.status)},
                              {"reason", r.reason},
                              {"failure", fusion::failure_name(r.failure)},
                              {"group", r.group},
                              {"frames", r.frames},
                              {"texture", r.texture},
                              {"rim_noise", r.rim_noise},
                              {"faces_removed", r.faces_removed},
                              {"faces_added", r.faces_added},
                              {"intact", fused && r.intact},
                              {"shape_deviation", r.shape_deviation},
                              {"alpha", fused && r.intact ? r.quality : 0.0}};
  if (!r.texture_reason.empty()) j["texture_reason"] = r.texture_reason;
  if (!p.expect.empty()) j["expect"] = p.expect;
  return j;
}

}  // namespace semanticmesh::pipeline
