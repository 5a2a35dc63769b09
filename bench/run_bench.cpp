// The district job end to end (`semanticmesh run`: read, split, fuse, write, report) on a
// synthetic district: components/s and buildings/s, with 1 and 2 threads (the speed-up
// is the ratio of the two real times).
//
//   build/bin/bench_run

#include <benchmark/benchmark.h>

#include <filesystem>

#include "semanticmesh/pipeline/district_job.hpp"
#include "semanticmesh/synth/district.hpp"

namespace {

namespace fs = std::filesystem;
using namespace semanticmesh;

struct District {
  fs::path dir = fs::temp_directory_path() / "semanticmesh-bench-run";
  size_t buildings = 12, placements = 0;
  District() {
    fs::remove_all(dir);
    synth::SynthOptions o;
    o.buildings = static_cast<int>(buildings);
    o.bad_placements = 0.05;
    auto r = synth::write_district(dir / "d", o);
    if (r) placements = r->placements;
  }
  ~District() { fs::remove_all(dir); }
};

const District& district() {
  static const District d;
  return d;
}

void BM_DistrictRun(benchmark::State& state) {
  const District& d = district();
  if (d.placements == 0) {
    state.SkipWithError("synth failed");
    return;
  }
  pipeline::RunOptions o;
  o.tiles.tiles = (d.dir / "d/tiles").string();
  o.footprints = (d.dir / "d/footprints.gpkg").string();
  o.placements = (d.dir / "d/placements.geojson").string();
  o.out = (d.dir / "out").string();
  o.threads = static_cast<int>(state.range(0));
  o.quiet = true;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove_all(o.out);
    state.ResumeTiming();
    if (pipeline::run_district_job(o) != 0) state.SkipWithError("the run failed");
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["components/s"] =
      benchmark::Counter(n * static_cast<double>(d.placements), benchmark::Counter::kIsRate);
  state.counters["buildings/s"] =
      benchmark::Counter(n * static_cast<double>(d.buildings), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_DistrictRun)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
