// The synthetic district generator: buildings per second for a whole district written to
// disk (meshes, references, tiles, textures, footprints, placements).
//
//   build/bin/bench_synth

#include <benchmark/benchmark.h>

#include <filesystem>

#include "semanticmesh/synth/district.hpp"

namespace {

namespace fs = std::filesystem;

void BM_SynthDistrict(benchmark::State& state) {
  const fs::path out = fs::temp_directory_path() / "semanticmesh-bench-synth";
  semanticmesh::synth::SynthOptions o;
  o.buildings = static_cast<int>(state.range(0));
  o.threads = static_cast<int>(state.range(1));
  for (auto _ : state) {
    fs::remove_all(out);
    auto r = semanticmesh::synth::write_district(out, o);
    if (!r) state.SkipWithError("synth failed");
  }
  fs::remove_all(out);
  state.counters["buildings/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * o.buildings), benchmark::Counter::kIsRate);
}

BENCHMARK(BM_SynthDistrict)
    ->ArgNames({"buildings", "threads"})
    ->Args({100, 1})
    ->Args({100, 2})
    ->Args({400, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
