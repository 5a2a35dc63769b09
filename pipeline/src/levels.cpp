#include "levels.hpp"

#include <oneapi/tbb/enumerable_thread_specific.h>
#include <oneapi/tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "glb_content.hpp"
#include "journal.hpp"
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/stopwatch.hpp"
#include "semanticmesh/fusion/hausdorff.hpp"
#include "semanticmesh/io/durable_file.hpp"
#include "semanticmesh/io/glb.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/texture_crop.hpp"
#include "semanticmesh/tiling/lod_simplify.hpp"
#include "tileset_input.hpp"

namespace semanticmesh::pipeline {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

// Positions closer than this are one when children meet again: their float32 GLBs,
// anchored apart, put a shared point a few micrometres apart.
constexpr double kWeldDistance = 1e-3;

// Row-major 3x3 inverse; nothing when singular.
std::optional<std::array<double, 9>> inverse3(const std::array<double, 9>& m) {
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  if (!std::isfinite(det) || det == 0) return std::nullopt;
  return std::array<double, 9>{(m[4] * m[8] - m[5] * m[7]) / det, (m[2] * m[7] - m[1] * m[8]) / det,
                               (m[1] * m[5] - m[2] * m[4]) / det, (m[5] * m[6] - m[3] * m[8]) / det,
                               (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
                               (m[3] * m[7] - m[4] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det,
                               (m[0] * m[4] - m[1] * m[3]) / det};
}

// The children's contents as one soup in the tile set's frame, one group per
// (building, part) and one material per texture.
class Merged {
 public:
  explicit Merged(const LocalFrame& frame) : frame_(frame) { soup.frame = frame; }

  // False (with `problem`) when the content has no anchor to take it back with.
  bool add(const io::GlbContent& c, std::string& problem) {
    if (!c.anchor) {
      problem = "it has no SemanticMesh anchor (scene extras): not a content this run wrote";
      return false;
    }
    const auto r = inverse3(c.anchor->enu_rotation);
    if (!r) {
      problem = "its anchor's ENU rotation is singular";
      return false;
    }
    const io::GlbAnchor& a = *c.anchor;
    const MeshSoup& s = c.soup;
    const int32_t base = static_cast<int32_t>(soup.positions.size());
    const int32_t uv_base = static_cast<int32_t>(soup.texcoords.size());
    for (const Vec3& e : s.positions) {
      Vec3 p{};
      for (int i = 0; i < 3; ++i)
        p[i] = a.enu_origin_local[i] + (*r)[3 * i] * e[0] + (*r)[3 * i + 1] * e[1] +
               (*r)[3 * i + 2] * e[2] + a.origin[i] - frame_.origin[i];
      soup.positions.push_back(p);
    }
    soup.texcoords.insert(soup.texcoords.end(), s.texcoords.begin(), s.texcoords.end());
    std::vector<int32_t> material(s.materials.size()), group(s.groups.size());
    for (size_t m = 0; m < s.materials.size(); ++m)
      material[m] = material_index(s.materials[m]);
    for (size_t g = 0; g < s.groups.size(); ++g)
      group[g] = group_index(
          s.groups[g], g < c.group_features.size() ? c.group_features[g] : io::GlbGroupFeature{});
    for (size_t f = 0; f < s.face_count(); ++f) {
      const Tri& t = s.triangles[f];
      const Tri& uv = s.triangle_texcoords[f];
      Tri tuv{kNone, kNone, kNone};
      for (int k = 0; k < 3; ++k) {
        if (uv[k] != kNone) tuv[k] = uv_base + uv[k];
      }
      soup.add_triangle({base + t[0], base + t[1], base + t[2]},
                        s.face_material[f] == kNone ? kNone : material[s.face_material[f]],
                        s.face_group[f] == kNone ? kNone : group[s.face_group[f]], tuv);
    }
    return true;
  }

  // One feature per building: what the coarsest levels keep of the semantics.
  void by_building() {
    std::map<std::string, int32_t> of_building;
    std::vector<SemanticGroup> groups;
    std::vector<io::GlbGroupFeature> features;
    std::vector<int32_t> remap(soup.groups.size());
    for (size_t g = 0; g < soup.groups.size(); ++g) {
      const std::string& b = features_[g].building_id;
      const auto [it, added] = of_building.emplace(b, static_cast<int32_t>(groups.size()));
      if (added) {
        SemanticGroup building;
        building.name = "building";
        groups.push_back(building);
        features.push_back({b, ""});
      }
      remap[g] = it->second;
    }
    for (int32_t& g : soup.face_group) {
      if (g != kNone) g = remap[g];
    }
    soup.groups = std::move(groups);
    features_ = std::move(features);
  }

  const std::vector<io::GlbGroupFeature>& features() const { return features_; }

  MeshSoup soup;

 private:
  int32_t material_index(const Material& m) {
    std::string key;
    if (m.texture_bytes) {
      key = "t" + std::to_string(std::hash<std::string>{}(*m.texture_bytes)) + ":" +
            std::to_string(m.texture_bytes->size());
    } else {
      key = "c" + m.name;
    }
    if (m.diffuse) {
      for (double d : *m.diffuse)
        key += ":" + std::to_string(d);
    }
    auto& candidates = materials_[key];
    for (int32_t k : candidates) {
      if (soup.materials[k] == m || (m.texture_bytes && soup.materials[k].texture_bytes &&
                                     *soup.materials[k].texture_bytes == *m.texture_bytes &&
                                     soup.materials[k].diffuse == m.diffuse))
        return k;
    }
    soup.materials.push_back(m);
    candidates.push_back(static_cast<int32_t>(soup.materials.size() - 1));
    return candidates.back();
  }

  int32_t group_index(const SemanticGroup& g, const io::GlbGroupFeature& f) {
    const auto key = std::make_tuple(f.building_id, g.name, static_cast<int>(g.semantic));
    const auto [it, added] = groups_.emplace(key, static_cast<int32_t>(soup.groups.size()));
    if (added) {
      soup.groups.push_back(g);
      features_.push_back(f);
    }
    return it->second;
  }

  const LocalFrame& frame_;
  std::map<std::string, std::vector<int32_t>> materials_;
  std::map<std::tuple<std::string, std::string, int>, int32_t> groups_;
  std::vector<io::GlbGroupFeature> features_;
};

double diagonal(const Bounds& b) {
  const double dx = b.max[0] - b.min[0], dy = b.max[1] - b.min[1], dz = b.max[2] - b.min[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

}  // namespace

GlbEncoding encoding_of(const json& inputs) {
  GlbEncoding e;
  e.meshopt = inputs.value("compress", "none") == "meshopt";
  e.webp = inputs.value("texture_format", "original") == "webp";
  e.crop_textures = inputs.value("texture_crop", "on") == "on";
  return e;
}

std::string level_uri(const std::string& name) {
  return "lod/" + name + ".glb";
}

Result<LevelPlan> plan_levels(const DistrictInputs& in) {
  std::vector<tiling::PlannedContent> contents;
  for (const Footprint& f : in.footprints) {
    double lo[2] = {std::numeric_limits<double>::infinity(),
                    std::numeric_limits<double>::infinity()};
    double hi[2] = {-lo[0], -lo[1]};
    for (const FootprintPolygon& p : f.polygons) {
      for (const Point2& q : p.outer) {
        for (int k = 0; k < 2; ++k) {
          lo[k] = std::min(lo[k], q[k]);
          hi[k] = std::max(hi[k], q[k]);
        }
      }
    }
    contents.push_back(
        {"buildings/" + file_stem(f.id) + ".glb", 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1])});
  }
  const io::TileSetLayout& layout = in.input.layout;
  for (size_t k = 0; k < layout.tiles.size() && k < in.input.extents.size(); ++k) {
    const tiling::TileExtent& e = in.input.extents[k];
    contents.push_back({"remainder/" + file_stem(layout.tiles[k].name) + ".glb",
                        0.5 * (e.lo[0] + e.hi[0]), 0.5 * (e.lo[1] + e.hi[1])});
  }
  Result<tiling::TilePlan> plan = tiling::plan_tile_tree(std::move(contents));
  if (!plan) return {std::nullopt, std::move(plan.diagnostics)};
  return make_result(LevelPlan{std::move(*plan), layout.frame}, std::move(plan.diagnostics));
}

ordered_json plan_record(const LevelPlan& p) {
  ordered_json contents = ordered_json::array();
  for (const tiling::PlannedContent& c : p.plan.contents)
    contents.push_back({c.uri, c.x, c.y});
  return {{"crs", to_string(p.frame.crs)},
          {"origin", {p.frame.origin[0], p.frame.origin[1], p.frame.origin[2]}},
          {"contents", std::move(contents)}};
}

Result<LevelPlan> plan_from_record(const json& r) {
  try {
    Result<Crs> crs = parse_crs(r.at("crs").get<std::string>());
    if (!crs) return {std::nullopt, std::move(crs.diagnostics)};
    LevelPlan out;
    out.frame.crs = *crs;
    for (int k = 0; k < 3; ++k)
      out.frame.origin[k] = r.at("origin").at(k).get<double>();
    std::vector<tiling::PlannedContent> contents;
    for (const json& c : r.at("contents"))
      contents.push_back(
          {c.at(0).get<std::string>(), c.at(1).get<double>(), c.at(2).get<double>()});
    Result<tiling::TilePlan> plan = tiling::plan_tile_tree(std::move(contents));
    if (!plan) return {std::nullopt, std::move(plan.diagnostics)};
    out.plan = std::move(*plan);
    return make_result(std::move(out), {});
  } catch (const std::exception& e) {
    return make_error<LevelPlan>(
        "", 0, std::string("the journal's levels line is malformed: ") + e.what());
  }
}

size_t downscale_textures(MeshSoup& soup, double texel, const LevelOptions& o,
                          const std::string& name, Diagnostics& d) {
  size_t resized = 0;
  std::vector<double> area(soup.materials.size(), 0.0), uv_area(soup.materials.size(), 0.0);
  for (size_t f = 0; f < soup.face_count(); ++f) {
    const int32_t m = soup.face_material[f];
    const Tri& uv = soup.triangle_texcoords[f];
    if (m == kNone || uv[0] == kNone || uv[1] == kNone || uv[2] == kNone) continue;
    area[m] += triangle_area(soup, f);
    const Vec2 &a = soup.texcoords[uv[0]], &b = soup.texcoords[uv[1]], &c = soup.texcoords[uv[2]];
    uv_area[m] += 0.5 * std::abs((b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]));
  }
  for (size_t m = 0; m < soup.materials.size(); ++m) {
    Material& mat = soup.materials[m];
    if (!mat.texture_bytes || uv_area[m] <= 0 || area[m] <= 0) continue;
    const auto size = io::image_dimensions(*mat.texture_bytes);
    if (!size) continue;
    const double texels = uv_area[m] * (*size)[0] * (*size)[1];
    const double now = std::sqrt(area[m] / texels);  // metres per texel
    const double factor = std::min(now < texel ? now / texel : 1.0, o.texture_shrink);
    if (!(factor < 1)) continue;
    const int w = std::max(o.min_texture_size, static_cast<int>(std::lround((*size)[0] * factor)));
    const int h = std::max(o.min_texture_size, static_cast<int>(std::lround((*size)[1] * factor)));
    if (w >= (*size)[0] && h >= (*size)[1]) continue;
    Result<ImageRgb> image = io::decode_image(*mat.texture_bytes, name + " texture " + mat.name);
    if (!image) {
      d.append(image.diagnostics);
      continue;
    }
    Result<std::string> jpeg =
        io::encode_jpeg(io::resize_image(*image, w, h), name, o.texture_quality);
    if (!jpeg) {
      d.append(jpeg.diagnostics);
      continue;
    }
    mat.texture_bytes = std::make_shared<const std::string>(std::move(*jpeg));
    mat.texture = fs::path(mat.texture).stem().string() + ".jpg";
    mat.texture_path.replace_filename(mat.texture);
    ++resized;
  }
  return resized;
}

LevelBuilt build_level(const fs::path& out, const std::string& name,
                       const std::vector<ordered_json>& children, const tiling::FrameToGlobe& globe,
                       const LocalFrame& frame, const LevelOptions& o) {
  const auto t0 = Clock::now();
  LevelBuilt built;
  const std::string uri = level_uri(name);
  const std::string file = (out / uri).string();
  Merged merged(frame);
  double child_error = 0;
  for (const ordered_json& child : children) {
    child_error = std::max(child_error, child.value("geometric_error", 0.0));
    const fs::path path = out / child.at("uri").get<std::string>();
    Result<io::GlbContent> c = io::read_glb(path);
    built.diagnostics.append(c.diagnostics);
    std::string problem;
    if (c && !merged.add(*c, problem)) built.diagnostics.error(path.string(), 0, problem);
    if (!c || !problem.empty()) {
      built.diagnostics.error(
          file, 0,
          "level " + name + " not made: its child " + path.string() + " could not be read back");
      return built;
    }
  }
  // Grown child by child, the arrays hold up to twice what they need: trimmed before
  // simplification adds its own.
  for (auto* v :
       {&merged.soup.triangles, &merged.soup.triangle_texcoords, &merged.soup.triangle_normals})
    v->shrink_to_fit();
  merged.soup.positions.shrink_to_fit();
  merged.soup.texcoords.shrink_to_fit();
  merged.soup.face_material.shrink_to_fit();
  merged.soup.face_group.shrink_to_fit();
  built.source_faces = merged.soup.face_count();
  if (built.source_faces == 0) return built;
  const double target = std::max(o.error_share * diagonal(bounds(merged.soup)), child_error);
  if (target > o.component_features_below) merged.by_building();

  tiling::SimplifyOptions so;
  so.max_error = target;
  so.weld_distance = kWeldDistance;
  if (o.encoding.meshopt) {
    // Quantized children put a shared point up to half their grid step apart (each on
    // its own box's grid, 65535 steps of its longest side): weld across that too.
    for (const ordered_json& child : children) {
      double extent = 0;
      for (int k = 0; k < 3; ++k)
        extent =
            std::max(extent, child["box_max"][k].get<double>() - child["box_min"][k].get<double>());
      so.weld_distance = std::max(so.weld_distance, 2 * extent / 65535);
    }
  }
  tiling::SimplifiedSoup simple = tiling::simplify_soup(merged.soup, so);
  double distance = 0;
  if (simple.soup.face_count() == 0) {  // nothing left to draw: keep the merge itself
    simple.soup = merged.soup;
  } else {
    // The distances need the merge's positions and faces only: its normals and texture
    // coordinates (a third of it) go before its search tree is built.
    for (Tri& t : merged.soup.triangle_normals)
      t = {kNone, kNone, kNone};
    for (Tri& t : merged.soup.triangle_texcoords)
      t = {kNone, kNone, kNone};
    std::vector<Vec3>().swap(merged.soup.normals);  // freed, not just emptied
    std::vector<Vec2>().swap(merged.soup.texcoords);
    // Both ways, sampled: the children's vertices (where collapses took vertices away)
    // to the level, and the level's faces every few error bounds (they are large and
    // flat) to the children. Denser sampling finds a few per cent more (tests/pipeline/
    // test_levels.cpp measures it again, every 0.5 m), at many times the cost.
    fusion::HausdorffOptions at_vertices, on_faces;
    at_vertices.vertices_only_below = std::numeric_limits<double>::infinity();
    on_faces.sample_spacing = 4 * target;
    distance = std::max(fusion::one_sided_hausdorff(merged.soup, simple.soup, at_vertices),
                        fusion::one_sided_hausdorff(simple.soup, merged.soup, on_faces));
  }
  const double error = distance + child_error;
  downscale_textures(simple.soup, error / o.screen_space_error, o, file, built.diagnostics);
  // Its children's textures in few atlases: one primitive (one draw call) per atlas, not
  // one per child's image.
  io::TexturePackOptions pack;
  pack.quality = o.texture_quality;
  io::pack_textures(simple.soup, pack, built.diagnostics);

  io::GlbOptions g;
  encode_as(o.encoding, g);
  g.building_id = "lod/" + name;
  g.group_features = merged.features();
  const Bounds box = bounds(simple.soup);
  const Vec3 anchor{0.5 * (box.min[0] + box.max[0]), 0.5 * (box.min[1] + box.max[1]), box.min[2]};
  Result<ordered_json> glb =
      write_glb_content_with(globe, frame, simple.soup, anchor, out, uri, std::move(g));
  built.diagnostics.append(glb.diagnostics);
  if (glb) {
    (*glb)["geometric_error"] = error;
    built.glb = std::move(*glb);
  }
  built.faces = simple.soup.face_count();
  built.seconds = seconds_since(t0);
  return built;
}

bool complete_levels(const fs::path& out, const JobEvents& events) {
  const fs::path path = out / "journal.jsonl";
  std::optional<json> plan_line;
  std::vector<std::pair<std::string, ordered_json>> contents;  // uri, glb (null: none)
  std::map<std::string, ordered_json> levels;                  // tile name -> glb
  LevelOptions options;
  Journal::for_each(path, [&](const json& e, uint64_t) {
    const std::string type = e.value("type", "");
    if (type == "levels" && !plan_line) plan_line = e["plan"];
    if (type == "run" && e.contains("inputs")) options.encoding = encoding_of(e["inputs"]);
    if (!e.contains("record") || !e["record"].contains("glb") || e["record"]["glb"].is_null())
      return;
    if (type == "level") levels[e["record"]["tile"].get<std::string>()] = e["record"]["glb"];
    if (type == "building" || type == "tile")
      contents.emplace_back(e["record"]["glb"]["uri"].get<std::string>(), e["record"]["glb"]);
  });
  if (!plan_line) return true;
  Result<LevelPlan> plan = plan_from_record(*plan_line);
  events.say(plan.diagnostics);
  if (!plan) return false;
  const tiling::TilePlan& p = plan->plan;
  LevelTracker tracker(p);
  std::vector<size_t> ready;
  auto add = [&](const std::vector<size_t>& more) {
    ready.insert(ready.end(), more.begin(), more.end());
  };
  for (const auto& [uri, glb] : contents)
    add(tracker.settle_content(uri, &glb));
  for (const tiling::PlannedContent& c : p.contents)
    add(tracker.settle_content(c.uri, nullptr));  // not written: none (repeats are ignored)
  // Levels a shard made count as made; their parents wait for them, so settle bottom-up.
  for (size_t n = p.nodes.size(); n-- > 0;) {
    const auto it = levels.find(p.nodes[n].name);
    if (it != levels.end()) add(tracker.settle_level(n, &it->second));
  }
  const Diagnostics folder = io::create_folders(out / "lod");
  events.say(folder);
  if (folder.has_errors()) return false;
  Result<Journal> journal = Journal::open(path, /*keep=*/true);
  events.say(journal.diagnostics);
  if (!journal) return false;
  oneapi::tbb::enumerable_thread_specific<std::optional<tiling::FrameToGlobe>> globes;
  bool ok = true;
  while (!ready.empty()) {
    std::vector<size_t> wave;
    for (size_t n : ready) {
      if (!tracker.settled(n)) wave.push_back(n);
    }
    std::sort(wave.begin(), wave.end());
    wave.erase(std::unique(wave.begin(), wave.end()), wave.end());
    ready.clear();
    std::vector<LevelBuilt> built(wave.size());
    oneapi::tbb::parallel_for(size_t{0}, wave.size(), [&](size_t i) {
      const std::vector<ordered_json> children = tracker.children(wave[i]);
      if (children.empty()) return;
      std::optional<tiling::FrameToGlobe>& globe = globes.local();
      if (!globe) {
        Result<tiling::FrameToGlobe> made = tiling::FrameToGlobe::create(plan->frame);
        built[i].diagnostics = made.diagnostics;
        if (!made) return;
        globe.emplace(std::move(*made));
      }
      try {
        built[i] = build_level(out, p.nodes[wave[i]].name, children, *globe, plan->frame, options);
      } catch (const std::exception& e) {
        built[i].diagnostics.error((out / level_uri(p.nodes[wave[i]].name)).string(), 0,
                                   std::string("internal error: ") + e.what());
      }
    });
    for (size_t i = 0; i < wave.size(); ++i) {
      events.say(built[i].diagnostics);
      const std::string& name = p.nodes[wave[i]].name;
      ordered_json sources = ordered_json::array();
      for (const ordered_json& c : tracker.children(wave[i]))
        sources.push_back(c["uri"]);
      const bool recorded =
          built[i].glb && journal->append({{"type", "level"},
                                           {"record",
                                            {{"tile", name},
                                             {"faces", built[i].faces},
                                             {"source_faces", built[i].source_faces},
                                             {"seconds", built[i].seconds},
                                             {"sources", sources},
                                             {"glb", *built[i].glb}}}});
      if (!recorded && built[i].source_faces > 0) ok = false;
      add(tracker.settle_level(wave[i], recorded ? &*built[i].glb : nullptr));
    }
  }
  return ok;
}

LevelTracker::LevelTracker(const tiling::TilePlan& plan)
    : plan_(plan),
      pending_(plan.nodes.size(), 0),
      content_settled_(plan.contents.size(), 0),
      level_settled_(plan.nodes.size(), 0),
      content_glb_(plan.contents.size()),
      level_glb_(plan.nodes.size()) {
  for (size_t k = 0; k < plan.contents.size(); ++k)
    content_of_uri_.emplace(plan.contents[k].uri, k);
  for (size_t n = 0; n < plan.nodes.size(); ++n)
    pending_[n] = static_cast<int>(plan.nodes[n].contents.size() + plan.nodes[n].children.size());
}

std::vector<size_t> LevelTracker::became_ready(size_t node) {
  if (--pending_[node] == 0 && !level_settled_[node]) return {node};
  return {};
}

std::vector<size_t> LevelTracker::settle_content(const std::string& uri, const ordered_json* glb) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = content_of_uri_.find(uri);
  if (it == content_of_uri_.end() || content_settled_[it->second]) return {};
  content_settled_[it->second] = 1;
  if (glb) content_glb_[it->second] = *glb;
  return became_ready(static_cast<size_t>(plan_.node_of_content[it->second]));
}

std::vector<size_t> LevelTracker::settle_level(size_t node, const ordered_json* glb) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (node >= level_settled_.size() || level_settled_[node]) return {};
  level_settled_[node] = 1;
  if (glb) level_glb_[node] = *glb;
  const int parent = plan_.nodes[node].parent;
  if (parent < 0) return {};
  return became_ready(static_cast<size_t>(parent));
}

std::vector<ordered_json> LevelTracker::children(size_t node) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<ordered_json> out;
  for (size_t k : plan_.nodes[node].contents) {
    if (content_glb_[k]) out.push_back(*content_glb_[k]);
  }
  for (size_t c : plan_.nodes[node].children) {
    if (level_glb_[c]) out.push_back(*level_glb_[c]);
  }
  return out;
}

bool LevelTracker::settled(size_t node) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return level_settled_[node] != 0;
}

}  // namespace semanticmesh::pipeline
