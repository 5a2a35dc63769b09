// Fusion cost per component (issue 8; the paper's figure 15 and table 3):
// - BM_FusePerComponent/faces:N - windows fused one after another into a closed box
//   building of about N faces (synth::make_facade_block: same façade, same density, same
//   window; only the size changes), each iteration one component: median, p90, mean.
// - BM_FusionSeries/<dataset> - every component of a dataset in order, the time of each:
//   two single buildings and two blocks (synthetic districts fused as one mesh). With
//   SEMANTICMESH_BENCH_OUT=DIR the per-component times go to DIR/fusion_series.json for
//   scripts/bench-report's figure; the counters give its table 3.
// - BM_SelectPatch, BM_Parameterize, BM_Deform/<frames> - method steps 3, 4 and 6 alone,
//   so that a regression can be placed.
// - BM_FuseSceauxDense - the windows at the 18 recesses detected on the dense real
//   Sceaux mesh (../shared/data/sceaux/scene_mesh_refine.ply, 175k faces; skipped
//   without it), each iteration one window: the dense-mesh figure of issue 20.
// - BM_PeerBoolean/faces:N, BM_PeerVoxel/faces:N/voxel_mm:M - the peers (baselines/) on
//   the same buildings and the same windows, the same counters as BM_FusePerComponent.
//
//   build/bin/bench_fusion [--benchmark_filter=...]     (scripts/bench runs it)

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "patch.hpp"  // fusion/src: step 3 is internal to fusion, timed here alone
#ifdef SEMANTICMESH_HAVE_EVAL
#include "semanticmesh/baselines/boolean.hpp"
#include "semanticmesh/baselines/voxel.hpp"
#endif
#include "semanticmesh/core/soup_edit.hpp"
#include "semanticmesh/core/topology.hpp"
#include "semanticmesh/core/vec_math.hpp"
#include "semanticmesh/fusion/deform.hpp"
#include "semanticmesh/fusion/fuser.hpp"
#include "semanticmesh/fusion/parameterize.hpp"
#include "semanticmesh/fusion/pose.hpp"
#include "semanticmesh/io/footprints.hpp"
#include "semanticmesh/io/mesh_file.hpp"
#include "semanticmesh/io/obj.hpp"
#include "semanticmesh/io/placements.hpp"
#include "semanticmesh/mesh/mesh.hpp"
#include "semanticmesh/synth/components.hpp"
#include "semanticmesh/synth/district.hpp"
#include "semanticmesh/synth/facade_block.hpp"

namespace {

namespace fs = std::filesystem;
using namespace semanticmesh;
using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// ---- inputs, made once per process -------------------------------------------------

struct Building {
  std::string name, label, kind;  // kind: "building" or "block"
  MeshSoup soup;
  std::unique_ptr<Mesh> mesh;
  std::vector<Placement> placements;  // in the mesh's frame
};

const Building& facade_block(size_t faces) {
  static std::map<size_t, std::unique_ptr<Building>> cache;
  auto& slot = cache[faces];
  if (!slot) {
    synth::FacadeBlockOptions o;
    o.faces = faces;
    synth::FacadeBlock block = synth::make_facade_block(o);
    slot = std::make_unique<Building>();
    slot->kind = "building";
    slot->soup = std::move(block.mesh);
    slot->placements = std::move(block.placements);
    Result<Mesh> mesh = build_mesh(slot->soup);
    if (mesh) slot->mesh = std::make_unique<Mesh>(std::move(*mesh));
  }
  return *slot;
}

// A synthetic district's buildings (before tiling) as one mesh, in the first building's
// frame, with every placement that should fuse: a city block.
const Building& district_block(int buildings) {
  static std::map<int, std::unique_ptr<Building>> cache;
  auto& slot = cache[buildings];
  if (slot) return *slot;
  slot = std::make_unique<Building>();
  slot->kind = "block";
  const fs::path dir =
      fs::temp_directory_path() / ("semanticmesh-bench-block-" + std::to_string(buildings));
  fs::remove_all(dir);
  synth::SynthOptions o;
  o.buildings = buildings;
  if (!synth::write_district(dir, o)) return *slot;
  Result<FootprintSet> footprints = io::read_footprints(dir / "footprints.gpkg");
  Result<PlacementSet> placements = io::read_placements(dir / "placements.geojson");
  if (!footprints || !placements) return *slot;
  std::optional<Vec3> origin;
  for (const Footprint& f : footprints->footprints) {
    Result<MeshSoup> soup = io::read_obj(dir / "buildings" / (f.id + ".obj"));
    if (!soup || !soup->frame) return *slot;
    if (!origin) origin = soup->frame->origin;
    for (Vec3& p : soup->positions) {
      for (int k = 0; k < 3; ++k)
        p[k] += soup->frame->origin[k] - (*origin)[k];
    }
    soup->frame.reset();
    append_soup(slot->soup, *soup);
  }
  for (Placement p : placements->placements) {
    if (p.expect != "fuse" || !origin) continue;
    for (int k = 0; k < 3; ++k)
      p.centre[k] -= (*origin)[k];
    slot->placements.push_back(std::move(p));
  }
  fs::remove_all(dir);
  Result<Mesh> mesh = build_mesh(slot->soup);
  if (mesh) slot->mesh = std::make_unique<Mesh>(std::move(*mesh));
  return *slot;
}

// `count` placements spread evenly over the building (all when it has fewer).
std::vector<Placement> spread(const std::vector<Placement>& all, size_t count) {
  if (all.size() <= count) return all;
  std::vector<Placement> out;
  for (size_t i = 0; i < count; ++i)
    out.push_back(all[i * all.size() / count]);
  return out;
}

// ---- statistics ---------------------------------------------------------------------

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double at = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(std::floor(at));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (at - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v)
    s += x;
  return v.empty() ? 0 : s / static_cast<double>(v.size());
}

// Slope of time against component index, in ms per 100 components: least squares
// through the medians of ten equal runs of components, so that a few slow outliers (a
// mesh array growing, the machine busy) do not tilt it.
double slope_per_100(const std::vector<double>& ms) {
  constexpr size_t kRuns = 10;
  if (ms.size() < 2 * kRuns) return 0;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t r = 0; r < kRuns; ++r) {
    const size_t from = r * ms.size() / kRuns, to = (r + 1) * ms.size() / kRuns;
    const double x = 0.5 * static_cast<double>(from + to - 1);
    const double y = percentile(std::vector<double>(ms.begin() + from, ms.begin() + to), 0.5);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = kRuns, den = n * sxx - sx * sx;
  return den == 0 ? 0 : 100.0 * (n * sxy - sx * sy) / den;
}

// Median of the last quarter of the components over the median of the first quarter.
double late_to_early(const std::vector<double>& ms) {
  if (ms.size() < 8) return 1;
  const size_t q = ms.size() / 4;
  const double early = percentile(std::vector<double>(ms.begin(), ms.begin() + q), 0.5);
  const double late = percentile(std::vector<double>(ms.end() - q, ms.end()), 0.5);
  return early > 0 ? late / early : 1;
}

void per_component_counters(benchmark::State& state, const std::vector<double>& ms) {
  state.counters["median_ms"] = percentile(ms, 0.5);
  state.counters["p90_ms"] = percentile(ms, 0.9);
  state.counters["mean_ms"] = mean(ms);
  state.counters["max_ms"] = ms.empty() ? 0 : *std::max_element(ms.begin(), ms.end());
  state.counters["components"] = static_cast<double>(ms.size());
}

// ---- our fusion ---------------------------------------------------------------------

// How many windows each size fuses: enough for a stable median, spread over the whole
// building; a building with fewer is fused again from the start (a fresh copy).
size_t components_for(size_t faces) {
  return faces >= 1000000 ? 200 : 120;
}

void BM_FusePerComponent(benchmark::State& state, size_t faces) {
  const Building& b = facade_block(faces);
  if (!b.mesh) return state.SkipWithError("the facade block did not build");
  const std::vector<Placement> ps = spread(b.placements, components_for(faces));
  std::vector<double> ms;
  size_t fused = 0, next = 0;
  double setup_ms = 0;
  std::unique_ptr<Mesh> mesh;
  std::unique_ptr<fusion::Fuser> fuser;
  for (auto _ : state) {
    if (next % ps.size() == 0) {  // a fresh building for each pass over the windows
      state.PauseTiming();
      fuser.reset();
      mesh = std::make_unique<Mesh>(*b.mesh);
      const auto start = Clock::now();
      fuser = std::make_unique<fusion::Fuser>(*mesh, synth::default_component_library());
      setup_ms = ms_since(start);
      state.ResumeTiming();
    }
    const Placement& p = ps[next % ps.size()];
    const auto start = Clock::now();
    const fusion::ComponentResult r = fuser->fuse(p, static_cast<int>(next % ps.size()) + 1);
    ms.push_back(ms_since(start));
    fused += r.status == fusion::ComponentResult::Status::Fused;
    ++next;
  }
  per_component_counters(state, ms);
  state.counters["faces"] = static_cast<double>(b.soup.face_count());
  state.counters["fused"] = static_cast<double>(fused);
  state.counters["setup_ms"] = setup_ms;  // the Fuser's search tree, once per building
}

// The dense Sceaux mesh and its detected window placements, read once; empty without
// ../shared/data.
struct Sceaux {
  std::unique_ptr<Mesh> mesh;
  std::vector<Placement> windows;
};
const Sceaux& sceaux_dense() {
  static const Sceaux s = [] {
    Sceaux out;
    const fs::path source(SEMANTICMESH_SOURCE_DIR);
    const fs::path file = source.parent_path() / "shared/data/sceaux/scene_mesh_refine.ply";
    if (!fs::exists(file)) return out;
    Result<MeshSoup> soup = io::read_mesh(file);
    Result<PlacementSet> set = io::read_placements(source / "tests/data/sceaux_placements.geojson");
    if (!soup.ok() || !set.ok()) return out;
    Result<Mesh> mesh = build_mesh(*soup);
    if (!mesh.ok()) return out;
    out.mesh = std::make_unique<Mesh>(std::move(*mesh));
    for (const Placement& p : set->placements) {
      if (p.building == "sceaux-refine-detected") out.windows.push_back(p);
    }
    return out;
  }();
  return s;
}

void BM_FuseSceauxDense(benchmark::State& state) {
  const Sceaux& s = sceaux_dense();
  if (!s.mesh || s.windows.empty()) return state.SkipWithError("../shared/data/sceaux is absent");
  fusion::FuseOptions o;
  o.min_scale = 0.15;  // the Sceaux unit is about a quarter of a metre
  // Where the time goes: each step's mean time per component, from the fuser's step hook
  // (the last step runs until fuse returns).
  std::map<std::string, double> step_ms;
  std::string current;
  Clock::time_point step_start;
  o.on_step = [&](const char* name) {
    const Clock::time_point now = Clock::now();
    if (!current.empty())
      step_ms[current] += std::chrono::duration<double, std::milli>(now - step_start).count();
    current = name;
    step_start = now;
  };
  std::vector<double> ms;
  size_t fused = 0, next = 0;
  std::unique_ptr<Mesh> mesh;
  std::unique_ptr<fusion::Fuser> fuser;
  for (auto _ : state) {
    if (next % s.windows.size() == 0) {  // a fresh copy of the mesh for each pass
      state.PauseTiming();
      fuser.reset();
      mesh = std::make_unique<Mesh>(*s.mesh);
      fuser = std::make_unique<fusion::Fuser>(*mesh, synth::default_component_library(), o);
      state.ResumeTiming();
    }
    const Placement& p = s.windows[next % s.windows.size()];
    const auto start = Clock::now();
    const fusion::ComponentResult r = fuser->fuse(p, static_cast<int>(next % s.windows.size()) + 1);
    ms.push_back(ms_since(start));
    if (!current.empty())
      step_ms[current] +=
          std::chrono::duration<double, std::milli>(Clock::now() - step_start).count();
    current.clear();
    fused += r.status == fusion::ComponentResult::Status::Fused;
    ++next;
  }
  per_component_counters(state, ms);
  state.counters["fused"] = static_cast<double>(fused);
  for (const auto& [name, total] : step_ms) {
    std::string key = "step_" + name + "_ms";
    std::replace(key.begin(), key.end(), ' ', '_');
    state.counters[key] = total / static_cast<double>(ms.size());
  }
}

struct Series {
  std::string name, label, kind;
  size_t components = 0, fused = 0, vertices_before = 0, vertices_after = 0;
  double total_s = 0;
  std::vector<double> times_ms;
};
std::vector<Series>& series_results() {
  static std::vector<Series> all;
  return all;
}

void BM_FusionSeries(benchmark::State& state, const Building* (*make)(), std::string name,
                     std::string label, size_t limit) {
  const Building& b = *make();
  if (!b.mesh || b.placements.empty()) return state.SkipWithError("the dataset did not build");
  const std::vector<Placement> ps(b.placements.begin(),
                                  b.placements.begin() + std::min(limit, b.placements.size()));
  Series s;
  for (auto _ : state) {
    state.PauseTiming();
    Mesh mesh = *b.mesh;
    s = Series{};
    s.name = name;
    s.label = label;
    s.kind = b.kind;
    s.vertices_before = mesh.surface().number_of_vertices();
    fusion::Fuser fuser(mesh, synth::default_component_library());
    state.ResumeTiming();
    const auto all = Clock::now();
    for (size_t i = 0; i < ps.size(); ++i) {
      const auto start = Clock::now();
      const fusion::ComponentResult r = fuser.fuse(ps[i], static_cast<int>(i) + 1);
      s.times_ms.push_back(ms_since(start));
      s.fused += r.status == fusion::ComponentResult::Status::Fused;
    }
    s.total_s = ms_since(all) / 1000.0;
    s.components = ps.size();
    s.vertices_after = mesh.surface().number_of_vertices();
  }
  per_component_counters(state, s.times_ms);
  state.counters["fused"] = static_cast<double>(s.fused);
  state.counters["vertices_before"] = static_cast<double>(s.vertices_before);
  state.counters["vertices_after"] = static_cast<double>(s.vertices_after);
  state.counters["total_s"] = s.total_s;
  state.counters["slope_ms_per_100"] = slope_per_100(s.times_ms);
  state.counters["late_to_early"] = late_to_early(s.times_ms);
  series_results().push_back(std::move(s));
}

const Building* building_100k() {
  return &facade_block(100000);
}
const Building* building_1m() {
  return &facade_block(1000000);
}
const Building* block_12() {
  return &district_block(12);
}
const Building* block_40() {
  return &district_block(40);
}

// ---- steps alone --------------------------------------------------------------------

// A window of the 100k-face block, half-way up its first wall, and its seed face.
struct StepInput {
  const Building* building = nullptr;
  Placement placement;
  FaceIndex seed_face;
  Vec3 seed_point{0, 0, 0};
  double radius = 0;
};

const StepInput& step_input() {
  static const StepInput in = [] {
    StepInput s;
    s.building = &facade_block(100000);
    if (!s.building->mesh) return s;
    s.placement = s.building->placements[s.building->placements.size() / 2];
    const SurfaceMesh& sm = s.building->mesh->surface();
    double best = 1e300;
    for (FaceIndex f : sm.faces()) {  // once: the Fuser's search tree is not what is timed
      Vec3 c{0, 0, 0};
      for (VertexIndex v : CGAL::vertices_around_face(sm.halfedge(f), sm)) {
        for (int k = 0; k < 3; ++k)
          c[k] += sm.point(v)[k] / 3;
      }
      const double d = norm(sub(c, s.placement.centre));
      if (d < best) {
        best = d;
        s.seed_face = f;
        s.seed_point = c;
      }
    }
    s.radius = 1.5 * 0.5 * std::hypot(s.placement.width, s.placement.height);
    return s;
  }();
  return in;
}

void BM_SelectPatch(benchmark::State& state) {
  const StepInput& in = step_input();
  if (!in.building || !in.building->mesh) return state.SkipWithError("no input");
  size_t faces = 0;
  for (auto _ : state) {
    fusion::detail::Patch patch = fusion::detail::select_patch(
        *in.building->mesh, in.seed_face, in.seed_point, in.seed_point, in.radius);
    faces = patch.faces.size();
    benchmark::DoNotOptimize(patch);
  }
  state.counters["patch_faces"] = static_cast<double>(faces);
}

void BM_Parameterize(benchmark::State& state) {
  const StepInput& in = step_input();
  if (!in.building || !in.building->mesh) return state.SkipWithError("no input");
  fusion::detail::Patch patch = fusion::detail::select_patch(
      *in.building->mesh, in.seed_face, in.seed_point, in.seed_point, in.radius);
  patch.geometry.x_axis = cross(in.placement.up, in.placement.normal);
  for (auto _ : state) {
    std::vector<Vec2> u = fusion::parameterize_geodesic_vectors(patch.geometry);
    benchmark::DoNotOptimize(u);
  }
  state.counters["patch_vertices"] = static_cast<double>(patch.geometry.positions.size());
}

// The window posed on the façade, its rim pinned a few millimetres off its rest place (a
// noisy wall), with the component's own frame or with per-rim-vertex surface frames.
void BM_Deform(benchmark::State& state, bool surface_frames) {
  const StepInput& in = step_input();
  const Component window = synth::default_component_library().front();
  fusion::Attempt<fusion::ComponentPose> pose =
      fusion::pose_from_placement(in.placement, window.spec);
  const auto loops = border_loops(window.mesh);
  if (!pose || loops.size() != 1) return state.SkipWithError("no pose");
  fusion::DeformInput d;
  for (const Vec3& q : window.mesh.positions)
    d.rest.push_back(pose->apply(q));
  d.triangles = window.mesh.triangles;
  d.rim = loops[0];
  for (size_t i = 0; i < d.rim.size(); ++i) {
    const double off = 0.004 * std::sin(0.7 * static_cast<double>(i));
    Vec3 t = d.rest[d.rim[i]];
    for (int k = 0; k < 3; ++k)
      t[k] += off * pose->normal[k];
    d.rim_target.push_back(t);
    if (surface_frames) {
      const Vec3 n =
          normalized(add(pose->normal, {0.05 * std::cos(0.7 * static_cast<double>(i)), 0, 0}));
      d.rim_rotation.push_back(fusion::minimal_rotation(pose->normal, n));
    }
  }
  for (auto _ : state) {
    Result<fusion::DeformResult> r = fusion::deform_component(d);
    if (!r) return state.SkipWithError("the deformation failed");
    benchmark::DoNotOptimize(r);
  }
  state.counters["component_vertices"] = static_cast<double>(d.rest.size());
}

// ---- peers (eval/baselines/; not in a build without eval/) ----------------------------
#ifdef SEMANTICMESH_HAVE_EVAL

// `Peer` is baselines::BooleanFuser or VoxelFuser: the same windows as ours at that size,
// fused one after another, a fresh building for each pass.
template <class Peer, class Options>
void BM_Peer(benchmark::State& state, size_t faces, Options options, size_t count) {
  const Building& b = facade_block(faces);
  const std::vector<Placement> ps = spread(b.placements, components_for(faces));
  std::vector<double> ms;
  size_t failed = 0, next = 0;
  std::unique_ptr<Peer> peer;
  std::string problem;
  for (auto _ : state) {
    if (next % count == 0) {
      state.PauseTiming();
      peer.reset();
      peer = std::make_unique<Peer>(b.soup, synth::default_component_library(), options);
      problem = peer->problem();
      state.ResumeTiming();
      if (!problem.empty()) {
        state.SkipWithError(problem.c_str());
        break;
      }
    }
    const baselines::BaselineResult r =
        peer->fuse(ps[next % count], static_cast<int>(next % count) + 1);
    ms.push_back(r.seconds * 1000.0);
    failed += r.status != baselines::BaselineResult::Status::Fused;
    ++next;
  }
  if (!problem.empty()) return;
  per_component_counters(state, ms);
  state.counters["faces"] = static_cast<double>(b.soup.face_count());
  state.counters["failed"] = static_cast<double>(failed);
}

#endif  // SEMANTICMESH_HAVE_EVAL

void register_all() {
  for (size_t faces : {10000u, 100000u, 1000000u}) {
    benchmark::RegisterBenchmark(("BM_FusePerComponent/faces:" + std::to_string(faces)).c_str(),
                                 BM_FusePerComponent, faces)
        ->Iterations(static_cast<benchmark::IterationCount>(components_for(faces)))
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  struct Dataset {
    const char* name;
    const Building* (*make)();
    const char* label;
    size_t limit;
  };
  const Dataset datasets[] = {
      {"building_100k", building_100k, "Box building, 100k faces, 480 windows", 480},
      {"building_1m", building_1m, "Box building, 1M faces, first 1000 windows", 1000},
      {"block_12", block_12, "Block: 12 synthetic buildings as one mesh", 100000},
      {"block_40", block_40, "Block: 40 synthetic buildings as one mesh", 100000},
  };
  for (const Dataset& d : datasets) {
    benchmark::RegisterBenchmark((std::string("BM_FusionSeries/") + d.name).c_str(),
                                 BM_FusionSeries, d.make, std::string(d.name), std::string(d.label),
                                 d.limit)
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  }
  benchmark::RegisterBenchmark("BM_FuseSceauxDense", BM_FuseSceauxDense)
      ->Iterations(18)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime();
  benchmark::RegisterBenchmark("BM_SelectPatch", BM_SelectPatch)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Parameterize", BM_Parameterize)->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Deform/component_frames", BM_Deform, false)
      ->Unit(benchmark::kMicrosecond);
  benchmark::RegisterBenchmark("BM_Deform/surface_frames", BM_Deform, true)
      ->Unit(benchmark::kMicrosecond);

#ifdef SEMANTICMESH_HAVE_EVAL
  // The peers cost seconds per component on big buildings: a few components each.
  for (size_t faces : {10000u, 100000u, 1000000u}) {
    const size_t count = faces == 10000 ? 8 : faces == 100000 ? 3 : 2;
    benchmark::RegisterBenchmark(("BM_PeerBoolean/faces:" + std::to_string(faces)).c_str(),
                                 BM_Peer<baselines::BooleanFuser, baselines::BooleanOptions>, faces,
                                 baselines::BooleanOptions{}, count)
        ->Iterations(static_cast<benchmark::IterationCount>(count))
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (int voxel_mm : {50, 100, 200}) {
      // The grid grows with the building's skin: only the coarser sizes on big buildings.
      if ((faces == 100000 && voxel_mm < 100) || (faces == 1000000 && voxel_mm < 200)) continue;
      baselines::VoxelOptions o;
      o.voxel_size = voxel_mm / 1000.0;
      benchmark::RegisterBenchmark(
          ("BM_PeerVoxel/faces:" + std::to_string(faces) + "/voxel_mm:" + std::to_string(voxel_mm))
              .c_str(),
          BM_Peer<baselines::VoxelFuser, baselines::VoxelOptions>, faces, o, count)
          ->Iterations(static_cast<benchmark::IterationCount>(count))
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    }
  }
#endif
}

// DIR/fusion_series.json: the per-component times of every series that ran.
void write_series(const fs::path& dir) {
  if (series_results().empty()) return;
  fs::create_directories(dir);
  std::ofstream out(dir / "fusion_series.json");
  out << "{\"datasets\": [";
  bool first = true;
  for (const Series& s : series_results()) {
    out << (first ? "\n" : ",\n") << "  {\"name\": \"" << s.name << "\", \"label\": \"" << s.label
        << "\", \"kind\": \"" << s.kind << "\", \"components\": " << s.components
        << ", \"fused\": " << s.fused << ", \"vertices_before\": " << s.vertices_before
        << ", \"vertices_after\": " << s.vertices_after << ", \"total_s\": " << s.total_s
        << ", \"times_ms\": [";
    for (size_t i = 0; i < s.times_ms.size(); ++i)
      out << (i ? ", " : "") << s.times_ms[i];
    out << "]}";
    first = false;
  }
  out << "\n]}\n";
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  if (const char* dir = std::getenv("SEMANTICMESH_BENCH_OUT")) write_series(dir);
  return 0;
}
