#pragma once
// The district's levels of detail (internal to pipeline): every inner tile of the 3D
// Tiles tree gets a content of its own, the merged and simplified contents of its
// children, made from their GLB files as soon as the last of them is written - so the
// levels stream with the job, and a resumed run or a merge of shards, which find the
// same files, make the same levels byte for byte.

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "district_inputs.hpp"
#include "semanticmesh/core/diagnostics.hpp"
#include "semanticmesh/pipeline/glb_output.hpp"
#include "semanticmesh/pipeline/job_events.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "semanticmesh/tiling/tile_tree.hpp"

namespace semanticmesh::pipeline {

struct LevelOptions {
  // A level's error bound for simplification: this share of its content's diagonal (a
  // tile twice as large may be twice as coarse), and at least twice its children's.
  double error_share = 1.0 / 256;
  // Levels simplified by more than this (metres) have one feature per building (its id);
  // finer ones keep each component (a window, a door) as a feature with its properties.
  double component_features_below = 1.0;
  // The screen-space error a client allows (CesiumJS: 16 px): a texel of a level is made
  // no finer than its error over this, as finer ones could not be seen where it is drawn.
  double screen_space_error = 16;
  // ... and at most this share of its children's resolution (each side): a level holds
  // about a quarter of its children's texels, so the bytes fetched shrink as the view
  // widens even where the photographs are coarser than the screen can show.
  double texture_shrink = 0.5;
  int min_texture_size = 8;  // pixels, each side
  int texture_quality = 85;  // JPEG quality of downscaled textures
  GlbEncoding encoding;      // the run's: the levels' GLBs are encoded as its contents
};

// A run's encoding from its inputs (inputs_json's "compress", "texture_format" and "texture_crop").
GlbEncoding encoding_of(const nlohmann::json& inputs);

// The plan and the frame its contents are in: what the journal's "levels" line holds,
// so that the tile set can be made again from the journal alone (resume, merge).
struct LevelPlan {
  tiling::TilePlan plan;
  LocalFrame frame;
};

// Every content the district may have: a GLB per footprint (at its middle) and a
// remainder GLB per tile (at its extent's middle), in the tile set's frame.
Result<LevelPlan> plan_levels(const DistrictInputs& in);
nlohmann::ordered_json plan_record(const LevelPlan& plan);
Result<LevelPlan> plan_from_record(const nlohmann::json& record);

// What making one level gave: its GLB record ({"uri", "box_min", "box_max",
// "transform", "geometric_error"}) unless it failed or had nothing under it.
struct LevelBuilt {
  std::optional<nlohmann::ordered_json> glb;
  size_t faces = 0, source_faces = 0;  // its own, and its children's together
  double seconds = 0;
  Diagnostics diagnostics;
};

// The content of plan tile `node` (written to `out`/lod/<name>.glb) from its children's
// GLBs, whose records are `children`: read back with their features, taken to the tile
// set's frame, merged (materials with the same texture are one), welded and simplified
// (borders locked), textures downscaled; its geometric error is the measured Hausdorff
// distance to the merged children plus the largest of theirs - a bound on its distance
// to the full detail. Errors (no content): a child that cannot be read, a write error.
LevelBuilt build_level(const std::filesystem::path& out, const std::string& name,
                       const std::vector<nlohmann::ordered_json>& children,
                       const tiling::FrameToGlobe& globe, const LocalFrame& frame,
                       const LevelOptions& options = {});

// Each textured material's image made no finer than `texel` metres where its faces show
// it finer (measured: their area over the area of texture they use), and at most
// options.texture_shrink of its size, by resampling it (io::resize_image) and encoding it
// as JPEG; with texture_shrink 1 an image no finer is kept as it is. `name` names the
// content in diagnostics. Returns how many were resized.
size_t downscale_textures(MeshSoup& soup, double texel, const LevelOptions& options,
                          const std::string& name, Diagnostics& diagnostics);

// "lod/<name>.glb"
std::string level_uri(const std::string& name);

// The levels a folder's journal lacks, made from the files there (merge: the levels no
// one shard could make, over contents of several), each recorded in the journal. Every
// planned content is final there: one the journal does not list has none. Levels made
// in parallel, recorded in plan order. False (said) when one could not be made; nothing
// to do (true) when the journal has no levels plan.
bool complete_levels(const std::filesystem::path& out, const JobEvents& events);

// Which planned tiles may be made: a tile is ready when each of its contents and inner
// tiles is settled - written (with its record) or known never to be. Thread-safe.
class LevelTracker {
 public:
  explicit LevelTracker(const tiling::TilePlan& plan);
  // A content settled: the tiles that became ready (at most one). Unknown uris and
  // repeats are ignored.
  std::vector<size_t> settle_content(const std::string& uri, const nlohmann::ordered_json* glb);
  // A planned tile settled (made, or never to be): the tiles that became ready.
  std::vector<size_t> settle_level(size_t node, const nlohmann::ordered_json* glb);
  // The records of a ready tile's written children: its contents by uri, then its inner
  // tiles in quadrant order.
  std::vector<nlohmann::ordered_json> children(size_t node) const;
  bool settled(size_t node) const;

 private:
  std::vector<size_t> became_ready(size_t node);

  const tiling::TilePlan& plan_;
  mutable std::mutex mutex_;
  std::map<std::string, size_t> content_of_uri_;
  std::vector<int> pending_;  // per tile: children not settled yet
  std::vector<char> content_settled_, level_settled_;
  std::vector<std::optional<nlohmann::ordered_json>> content_glb_, level_glb_;
};

}  // namespace semanticmesh::pipeline
