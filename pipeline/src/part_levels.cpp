// A part's levels of detail (part_run.hpp): the plan written to the journal, every
// content settled as the graph decides it (a building recorded, a remainder written, a
// footprint no tile gave a face, a tile that could not be read), and each level made by
// the level node as soon as all under it is settled. A resumed run makes its levels
// again where their children differ from the earlier run's; a part makes
// only the levels all of whose contents are its own, merge the rest.

#include <algorithm>

#include "part_run.hpp"

namespace semanticmesh::pipeline {

namespace fs = std::filesystem;

bool PartRun::plan_levels_of_detail() {
  Result<LevelPlan> plan = plan_levels(in_);
  state_.say(plan.diagnostics);
  if (!plan) return false;
  level_plan_.emplace(std::move(*plan));
  levels_.emplace(level_plan_->plan);
  level_remade_.assign(level_plan_->plan.nodes.size(), 0);
  tiles_left_.assign(in_.footprints.size(), 0);
  released_.assign(in_.footprints.size(), 0);
  for (size_t k = 0; k < layout_.tiles.size(); ++k) {
    for (int32_t f : splitter_.footprints_of_tile(k))
      ++tiles_left_[f];
  }
  const fs::path journal = state_.out("journal.jsonl");
  bool planned = false;
  Journal::for_each(journal, [&](const nlohmann::json& e, uint64_t) {
    if (e.value("type", "") == "levels") planned = true;
    settle_from_journal(e);
  });
  // The plan, for the tile set made from the journal alone (at the end, after a resume,
  // by merge); a resumed run's is there already, being of the same inputs.
  if (!planned && !state_.record({{"type", "levels"}, {"plan", plan_record(*level_plan_)}})) {
    o_.events.error(journal.string(), "cannot write the levels of detail's plan to the journal");
    return false;
  }
  return true;
}

// What an earlier run finished (resume): its buildings and remainders, written or not.
void PartRun::settle_from_journal(const nlohmann::json& e) {
  const std::string type = e.value("type", "");
  if (type == "level" && e["record"].contains("glb")) {  // the last of each tile's
    prior_levels_[e["record"]["tile"].get<std::string>()] = e["record"];
    return;
  }
  if (type != "building" && type != "tile") return;
  const nlohmann::json& r = e["record"];
  const ordered_json glb = r.contains("glb") ? ordered_json(r["glb"]) : ordered_json();
  const std::string uri = type == "building"
                              ? "buildings/" + file_stem(r["id"].get<std::string>()) + ".glb"
                              : "remainder/" + file_stem(r["tile"].get<std::string>()) + ".glb";
  std::vector<size_t> ready = levels_->settle_content(uri, glb.is_null() ? nullptr : &glb);
  ready_levels_.insert(ready_levels_.end(), ready.begin(), ready.end());
}

// After the split node passed `tile`: footprints whose every tile it has now passed and
// that gave no building (no face anywhere) have none.
void PartRun::settle_footprints_of(size_t tile) {
  if (!levels_) return;
  for (int32_t f : splitter_.footprints_of_tile(tile)) {
    if (--tiles_left_[f] != 0 || released_[f] || !selection_.own_footprint[f]) continue;
    const std::string& id = in_.footprints[f].id;
    if (state_.done_buildings.count(id)) continue;  // settled from the journal
    send_levels(levels_->settle_content("buildings/" + file_stem(id) + ".glb", nullptr));
  }
}

void PartRun::send_levels(const std::vector<size_t>& ready) {
  for (size_t n : ready)
    level_node_->try_put(n);
}

// The level node (in parallel): one level made from its children's files, recorded, and
// its parent sent on when that is ready too. A level that cannot be made costs itself:
// its parent is made from the others.
void PartRun::make_level(size_t node) {
  const std::string& name = level_plan_->plan.nodes[node].name;
  std::optional<ordered_json> glb;
  try {
    const std::vector<ordered_json> children = levels_->children(node);
    ordered_json sources = ordered_json::array();
    for (const ordered_json& c : children)
      sources.push_back(c["uri"]);
    // An earlier run's level (resume) stands when made of the same children, none of
    // them made again: it is a function of their files.
    const auto prior = prior_levels_.find(name);
    bool reuse = prior != prior_levels_.end() &&
                 prior->second.value("sources", ordered_json()) == nlohmann::json(sources);
    for (size_t c : level_plan_->plan.nodes[node].children)
      reuse = reuse && !level_remade_[c];
    if (reuse) {
      glb = ordered_json(prior->second["glb"]);
    } else if (!children.empty()) {
      level_remade_[node] = 1;
      state_.failures.maybe_throw("level", name);
      std::optional<tiling::FrameToGlobe>& globe = globes_.local();
      if (!globe) {
        Result<tiling::FrameToGlobe> made = tiling::FrameToGlobe::create(layout_.frame);
        state_.say(made.diagnostics);
        if (made) globe.emplace(std::move(*made));
      }
      LevelBuilt built;
      LevelOptions options;
      options.encoding = o_.glb_encoding;
      if (globe)
        built = build_level(fs::path(o_.out), name, children, *globe, layout_.frame, options);
      state_.say(built.diagnostics);
      const ordered_json record = {{"tile", name},
                                   {"faces", built.faces},
                                   {"source_faces", built.source_faces},
                                   {"seconds", built.seconds},
                                   {"sources", sources},
                                   {"glb", built.glb ? *built.glb : ordered_json()}};
      if (built.glb && state_.record({{"type", "level"}, {"record", record}})) {
        glb = std::move(built.glb);
      } else {
        std::lock_guard<std::mutex> lock(state_.mutex);
        state_.write_failed = true;
        state_.unwritten_tiles.push_back(level_uri(name));
      }
    }
  } catch (...) {
    state_.say_internal_error("level of detail " + name + ": " + current_exception_message());
    glb.reset();
  }
  send_levels(levels_->settle_level(node, glb ? &*glb : nullptr));
}

}  // namespace semanticmesh::pipeline
