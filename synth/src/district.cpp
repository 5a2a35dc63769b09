#include "semanticmesh/synth/district.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "building_mesh.hpp"
#include "components_plan.hpp"
#include "layout.hpp"
#include "semanticmesh/io/component_library.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/jpeg.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/io/tileset_metadata.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/tiling/geodesy.hpp"
#include "tiles.hpp"

namespace semanticmesh::synth {
namespace {

namespace fs = std::filesystem;
using namespace detail;

constexpr int kJpegQuality = 88;

Diagnostics check_options(const SynthOptions& o) {
  Diagnostics d;
  if (o.buildings < 1 || o.buildings > 100000)
    d.error("", 0, "--buildings must be between 1 and 100000");
  if (!(o.tile_size >= 10 && o.tile_size <= 10000))
    d.error("", 0, "--tile-size must be between 10 and 10000 metres");
  if (!(o.bad_placements >= 0 && o.bad_placements <= 1))
    d.error("", 0, "--bad-placements is a fraction of the valid placements, between 0 and 1");
  if (o.facade_kinds.empty()) d.error("", 0, "--facade-kinds must name at least one kind");
  if (o.crs.kind == Crs::Kind::Enu)
    d.error("", 0, "--crs must be a projected CRS in metres (EPSG code or WKT)");
  if (!std::isfinite(o.origin[0]) || !std::isfinite(o.origin[1]))
    d.error("", 0, "--origin must be two finite numbers");
  return d;
}

// Refuses to write into a folder that holds anything but an earlier synth output, and
// clears such an output, so no stale tile survives from a larger earlier district.
Diagnostics prepare_folder(const fs::path& out) {
  Diagnostics d;
  std::error_code ec;
  if (fs::exists(out, ec) && !fs::is_empty(out, ec)) {
    if (!fs::exists(out / "summary.json")) {
      d.error(out.string(), 0,
              "the folder is not empty and is not a synth output: choose an empty or new folder");
      return d;
    }
    for (const char* sub : {"tiles", "buildings", "reference", "components"})
      fs::remove_all(out / sub, ec);
    for (const char* file : {"footprints.gpkg", "placements.geojson", "summary.json"})
      fs::remove(out / file, ec);
  }
  for (const char* sub : {"tiles/Data", "buildings", "reference", "components"}) {
    fs::create_directories(out / sub, ec);
    if (ec) {
      d.error((out / sub).string(), 0, "cannot create the folder: " + ec.message());
      return d;
    }
  }
  return d;
}

// Building meshes are made district-local; their files are relative to the lot centre.
void to_building_frame(MeshSoup& m, const BuildingPlan& p, const SynthOptions& o) {
  for (Vec3& q : m.positions) {
    q[0] -= p.lot_centre[0];
    q[1] -= p.lot_centre[1];
  }
  m.frame = LocalFrame{o.crs, {o.origin[0] + p.lot_centre[0], o.origin[1] + p.lot_centre[1], 0.0}};
}

struct BuildingResult {
  Diagnostics diagnostics;
  size_t photo_faces = 0, reference_faces = 0;
  std::string placement_lines;  // GeoJSON features, one per line, streamed to the file
  size_t valid = 0, bad = 0;
};

BuildingResult write_building(const fs::path& out, const BuildingPlan& p, const SynthOptions& o,
                              const std::vector<Component>& library) {
  BuildingResult r;
  const std::vector<PlannedComponent> comps = plan_components(p, o.seed, o.bad_placements);
  PhotoBuilding photo = make_photogrammetric(p, comps, o.seed);
  to_building_frame(photo.mesh, p, o);
  io::ObjWriteOptions w;
  w.comment = "synthetic photogrammetric mesh of building " + p.id + " (" +
              facade_kind_name(p.facade) + " facade)";
  r.diagnostics.append(
      io::write_jpeg(out / "buildings" / (p.id + ".jpg"), photo.texture, kJpegQuality));
  r.diagnostics.append(io::write_obj(photo.mesh, out / "buildings" / (p.id + ".obj"), w));
  MeshSoup reference = make_reference(p, comps, library);
  to_building_frame(reference, p, o);
  w.comment = "exact reference model of building " + p.id;
  r.diagnostics.append(io::write_obj(reference, out / "reference" / (p.id + ".obj"), w));
  r.photo_faces = photo.mesh.face_count();
  r.reference_faces = reference.face_count();
  for (const PlannedComponent& pc : comps) {
    Placement pl = pc.written;
    pl.centre[0] += o.origin[0];
    pl.centre[1] += o.origin[1];
    if (!r.placement_lines.empty()) r.placement_lines += ",\n";
    r.placement_lines += io::format_placement_feature(pl);
    (pc.valid ? r.valid : r.bad)++;
  }
  return r;
}

struct TileResult {
  Diagnostics diagnostics;
  size_t faces = 0;
  std::vector<int> buildings;
};

TileResult write_tile(const fs::path& out, const TileIndex& t,
                      const std::vector<BuildingPlan>& plans, const SynthOptions& o) {
  TileResult r;
  TileContent tile = make_tile(t, o.tile_size, plans, o.seed);
  const fs::path dir = out / "tiles" / "Data" / t.name();
  std::error_code ec;
  fs::create_directories(dir, ec);
  r.diagnostics.append(io::write_jpeg(dir / (t.name() + ".jpg"), tile.texture, kJpegQuality));
  r.diagnostics.append(io::write_obj(tile.mesh, dir / (t.name() + ".obj")));
  r.faces = tile.mesh.face_count();
  r.buildings = std::move(tile.buildings);
  return r;
}

Result<FootprintSet> footprints_of(const std::vector<BuildingPlan>& plans, const SynthOptions& o) {
  FootprintSet set;
  set.crs = o.footprint_crs ? *o.footprint_crs : o.crs;
  std::optional<tiling::CrsTransform> transform;
  if (o.footprint_crs) {
    Result<tiling::CrsTransform> t = tiling::CrsTransform::create(o.crs, *o.footprint_crs);
    if (!t) return {std::nullopt, std::move(t.diagnostics)};
    transform.emplace(std::move(*t));
  }
  Diagnostics d;
  for (const BuildingPlan& p : plans) {
    Footprint f;
    f.id = p.id;
    f.height = p.height();
    f.facade_kind = facade_kind_name(p.facade);
    FootprintPolygon poly;
    for (size_t r = 0; r < p.rings.size(); ++r) {
      Ring ring = footprint_ring(p.rings[r]);
      for (Point2& q : ring) {
        q = {q[0] + o.origin[0], q[1] + o.origin[1]};
        if (transform) {
          Result<Vec3> moved = transform->apply({q[0], q[1], 0.0});
          if (!moved) {
            d.append(moved.diagnostics);
            continue;
          }
          q = {(*moved)[0], (*moved)[1]};
        }
      }
      (r == 0 ? poly.outer : poly.holes.emplace_back()) = std::move(ring);
    }
    f.polygons.push_back(std::move(poly));
    set.footprints.push_back(std::move(f));
  }
  return make_result(std::move(set), std::move(d));
}

std::vector<std::string> facade_kind_names(const std::vector<FacadeKind>& kinds) {
  std::vector<std::string> names;
  for (FacadeKind k : kinds)
    names.emplace_back(facade_kind_name(k));
  return names;
}

nlohmann::ordered_json summary_json(const SynthOptions& o, const std::vector<BuildingPlan>& plans,
                                    const std::vector<BuildingResult>& br,
                                    const std::vector<TileIndex>& tiles,
                                    const std::vector<TileResult>& tr, const SynthSummary& s) {
  nlohmann::ordered_json j;
  j["generator"] = "semanticmesh synth";
  j["options"] = {
      {"buildings", o.buildings},
      {"seed", o.seed},
      {"tile_size", o.tile_size},
      {"crs", to_string(o.crs)},
      {"origin", {o.origin[0], o.origin[1]}},
      {"footprint_crs", o.footprint_crs ? to_string(*o.footprint_crs) : to_string(o.crs)},
      {"bad_placements", o.bad_placements},
      {"facade_kinds", facade_kind_names(o.facade_kinds)}};
  j["counts"] = {{"buildings", s.buildings},
                 {"tiles", s.tiles},
                 {"tile_faces", s.tile_faces},
                 {"building_faces", s.building_faces},
                 {"reference_faces", s.reference_faces},
                 {"placements", s.placements},
                 {"valid_placements", s.valid_placements},
                 {"bad_placements", s.bad_placements},
                 {"buildings_on_several_tiles", s.buildings_on_several_tiles}};
  j["tileset"] = {{"srs", to_string(o.crs)}, {"srs_origin", {o.origin[0], o.origin[1], 0.0}}};
  std::vector<std::vector<std::string>> tiles_of_building(plans.size());
  for (size_t t = 0; t < tiles.size(); ++t) {
    for (int b : tr[t].buildings)
      tiles_of_building[b].push_back(tiles[t].name());
  }
  auto& jb = j["buildings"] = nlohmann::ordered_json::array();
  for (size_t i = 0; i < plans.size(); ++i) {
    const BuildingPlan& p = plans[i];
    jb.push_back(
        {{"id", p.id},
         {"shape", shape_name(p.shape)},
         {"facade_kind", facade_kind_name(p.facade)},
         {"floors", p.floors},
         {"roof", p.roof == Roof::Gable ? "gable" : "flat"},
         {"height", p.height()},
         {"frame",
          {{"srs", to_string(o.crs)},
           {"origin", {o.origin[0] + p.lot_centre[0], o.origin[1] + p.lot_centre[1], 0.0}}}},
         {"faces", br[i].photo_faces},
         {"reference_faces", br[i].reference_faces},
         {"placements", br[i].valid + br[i].bad},
         {"valid_placements", br[i].valid},
         {"tiles", tiles_of_building[i]}});
  }
  return j;
}

}  // namespace

Result<SynthSummary> write_district(const fs::path& out, const SynthOptions& o) {
  Diagnostics d = check_options(o);
  if (d.has_errors()) return {std::nullopt, std::move(d)};
  if (Result<tiling::CrsTransform> t = tiling::CrsTransform::create(o.crs, *parse_crs("EPSG:4326"));
      !t) {
    return {std::nullopt, std::move(t.diagnostics)};
  }
  d.append(prepare_folder(out));
  if (d.has_errors()) return {std::nullopt, std::move(d)};

  const auto start = std::chrono::steady_clock::now();
  auto log = [&](const std::string& what) {
    if (!o.progress) return;
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char line[32];
    std::snprintf(line, sizeof line, "%6.1f s  ", s);
    o.progress(line + what);
  };
  const std::vector<BuildingPlan> plans = plan_district(o);
  const std::vector<Component> library = default_component_library();
  const std::vector<TileIndex> tiles = tiles_of(district_extent(o), o.tile_size);
  log("planned " + std::to_string(plans.size()) + " buildings on " + std::to_string(tiles.size()) +
      " tiles");

  tbb::task_arena arena(o.threads > 0 ? o.threads : tbb::task_arena::automatic);
  // Buildings in chunks: parallel inside a chunk, placements appended to the file in
  // building order after it, so neither memory nor the bytes depend on the district's
  // size or the threads.
  const fs::path placements_part = out / "placements.geojson.part";
  std::ofstream placements(placements_part, std::ios::binary);
  placements << io::format_placements_header(o.crs);
  std::vector<BuildingResult> br(plans.size());
  SynthSummary s;
  bool any_placement = false;
  constexpr size_t kChunk = 64;
  for (size_t first = 0; first < plans.size(); first += kChunk) {
    const size_t last = std::min(plans.size(), first + kChunk);
    arena.execute([&] {
      tbb::parallel_for(first, last,
                        [&](size_t i) { br[i] = write_building(out, plans[i], o, library); });
    });
    for (size_t i = first; i < last; ++i) {
      BuildingResult& r = br[i];
      if (!r.placement_lines.empty()) {
        placements << (any_placement ? ",\n" : "\n") << r.placement_lines;
        any_placement = true;
      }
      std::string().swap(r.placement_lines);
      d.append(r.diagnostics);
      r.diagnostics = {};
      s.building_faces += r.photo_faces;
      s.reference_faces += r.reference_faces;
      s.valid_placements += r.valid;
      s.bad_placements += r.bad;
    }
  }
  placements << io::format_placements_footer(!any_placement);
  placements.close();
  if (!placements)
    d.error((out / "placements.geojson").string(), 0, "cannot write the placements (disk full?)");
  log("wrote buildings/ and reference/");
  std::vector<TileResult> tr(tiles.size());
  arena.execute([&] {
    tbb::parallel_for(size_t{0}, tiles.size(),
                      [&](size_t i) { tr[i] = write_tile(out, tiles[i], plans, o); });
  });
  log("wrote tiles/");

  s.buildings = static_cast<int>(plans.size());
  s.tiles = static_cast<int>(tiles.size());
  s.placements = s.valid_placements + s.bad_placements;
  std::vector<int> tiles_per_building(plans.size(), 0);
  for (TileResult& r : tr) {
    d.append(r.diagnostics);
    s.tile_faces += r.faces;
    for (int b : r.buildings)
      ++tiles_per_building[b];
  }
  for (int n : tiles_per_building)
    s.buildings_on_several_tiles += n > 1;

  d.append(io::write_tileset_metadata(out / "tiles" / "metadata.xml",
                                      LocalFrame{o.crs, {o.origin[0], o.origin[1], 0}}));
  d.append(io::write_component_library(out / "components", library));
  std::error_code moved;
  fs::rename(placements_part, out / "placements.geojson", moved);
  if (moved)
    d.error((out / "placements.geojson").string(), 0,
            "cannot move the file into place: " + moved.message());
  Result<FootprintSet> footprints = footprints_of(plans, o);
  d.append(footprints.diagnostics);
  if (footprints) d.append(io::write_footprints(out / "footprints.gpkg", *footprints));
  if (d.has_errors()) return {std::nullopt, std::move(d)};
  // summary.json last: its presence says the output is complete.
  std::ofstream js(out / "summary.json.part", std::ios::binary);
  js << summary_json(o, plans, br, tiles, tr, s).dump(2) << '\n';
  js.close();
  std::error_code ec;
  if (!js) {
    d.error((out / "summary.json").string(), 0, "cannot write the summary (disk full?)");
  } else {
    fs::rename(out / "summary.json.part", out / "summary.json", ec);
    if (ec)
      d.error((out / "summary.json").string(), 0,
              "cannot move the summary into place: " + ec.message());
  }
  log("done: " + std::to_string(s.placements) + " placements, " + std::to_string(s.tile_faces) +
      " tile faces");
  return make_result(std::move(s), std::move(d));
}

}  // namespace semanticmesh::synth
