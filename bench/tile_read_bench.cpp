// Reading tile sets, per format: the same synthetic district (synth, 20 buildings) as
// ContextCapture OBJ, as OSGB written by osgconv (tests/support/make_osgb_tileset.sh, a
// PagedLOD tree read to its finest level) and as 3D Tiles written by gltfpack,
// gltf-pipeline and 3d-tiles-tools (tests/support/make_3dtiles_tileset.sh): plain glb,
// meshopt-compressed, quantized + meshopt, Draco, b3dm. Each iteration reads every tile as
// `run` does (pipeline's read_tile: 3D Tiles brought from ECEF into EPSG:32650, positions
// welded). Counters: faces/s and MB/s of the tile set's files; MB and faces per pass.
//
//   build/bin/bench_tile_read [--benchmark_filter=osgb]
//
// The tile sets are made once, in a temporary folder removed at exit; making them needs
// osgconv and the npm tools scripts/setup installs (a benchmark whose set could not be
// made is skipped, saying why).

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <string>

#include "semanticmesh/io/osgb.hpp"
#include "semanticmesh/synth/district.hpp"
#include "tileset_input.hpp"

namespace {

namespace fs = std::filesystem;
using namespace semanticmesh;

struct Sets {
  fs::path dir;
  std::string problem;  // why the sets could not be made
  ~Sets() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

const Sets& sets() {
  static const Sets s = [] {
    Sets out;
    std::string dir = (fs::temp_directory_path() / "semanticmesh-bench-tiles-XXXXXX").string();
    if (!mkdtemp(dir.data())) {
      out.problem = "no temporary folder";
      return out;
    }
    out.dir = dir;
    synth::SynthOptions o;
    o.buildings = 20;
    if (!synth::write_district(out.dir / "d", o)) {
      out.problem = "synth failed";
      return out;
    }
    const std::string src = (out.dir / "d/tiles").string();
    const std::string osgb = std::string(SEMANTICMESH_SOURCE_DIR) +
                             "/tests/support/make_osgb_tileset.sh '" + src + "' '" +
                             (out.dir / "osgb").string() + "' > '" + dir + "/osgb.log' 2>&1";
    const std::string t3d = std::string(SEMANTICMESH_SOURCE_DIR) +
                            "/tests/support/make_3dtiles_tileset.sh '" + src + "' '" +
                            (out.dir / "3dtiles").string() +
                            "' '" SEMANTICMESH_TILES3D_FIXTURE "' '" SEMANTICMESH_SOURCE_DIR
                            "/tools/node_modules/.bin' > '" +
                            dir + "/3dtiles.log' 2>&1";
    if (std::system(osgb.c_str()) != 0) out.problem += "the OSGB set (see osgb.log); ";
    if (std::system(t3d.c_str()) != 0) out.problem += "the 3D Tiles sets (see 3dtiles.log)";
    return out;
  }();
  return s;
}

size_t bytes_under(const fs::path& p) {
  std::error_code ec;
  if (fs::is_regular_file(p, ec)) return fs::file_size(p, ec);
  size_t n = 0;
  for (fs::recursive_directory_iterator it(p, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec)) n += it->file_size(ec);
  return n;
}

void read_all(benchmark::State& state, const fs::path& tiles,
              const std::vector<std::string>& more) {
  const Sets& s = sets();
  if (!fs::exists(tiles)) {
    state.SkipWithError(("could not make " + s.problem + " in " + s.dir.string()).c_str());
    return;
  }
  pipeline::TilesetArgs args;
  args.tiles = tiles.string();
  if (!more.empty()) args.srs = more[0], args.origin = more[1];
  Result<pipeline::TilesetInput> in = pipeline::open_tileset_input(args);
  if (!in) {
    state.SkipWithError("the tile set cannot be opened");
    return;
  }
  size_t faces = 0;
  for (auto _ : state) {
    faces = 0;
    for (size_t k = 0; k < in->layout.tiles.size(); ++k) {
      Result<MeshSoup> soup = pipeline::read_tile(*in, k);
      if (!soup) {
        state.SkipWithError(("tile " + in->layout.tiles[k].name + " cannot be read").c_str());
        return;
      }
      faces += soup->face_count();
      benchmark::DoNotOptimize(soup->positions.data());
    }
  }
  // The files a pass reads: the folder of a ContextCapture set, the contents of a 3D one.
  const fs::path folder = fs::is_directory(tiles) ? tiles : tiles.parent_path();
  const double mb = static_cast<double>(bytes_under(folder)) / 1e6;
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["MB"] = mb;
  state.counters["faces_per_second"] =
      benchmark::Counter(static_cast<double>(faces) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
  state.counters["MB_per_second"] =
      benchmark::Counter(mb * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

const std::vector<std::string> kFrame = {"EPSG:32650", "512000,3456000,0"};

void BM_ReadObj(benchmark::State& s) {
  read_all(s, sets().dir / "d/tiles", {});
}
void BM_ReadOsgb(benchmark::State& s) {
  read_all(s, sets().dir / "osgb", {});
}
// The OSGB reader without its trial processes (OsgbReadOptions::trial_process false, for
// trusted files): what the safety costs.
void BM_ReadOsgbWithoutTrial(benchmark::State& state) {
  const auto trusted_args = [] {
    pipeline::TilesetArgs args;
    args.tiles = (sets().dir / "osgb").string();
    return args;
  };
  io::OsgbReadOptions trusted;
  trusted.trial_process = false;
  Result<pipeline::TilesetInput> in = pipeline::open_tileset_input(trusted_args());
  if (!in) {
    state.SkipWithError(("could not make " + sets().problem).c_str());
    return;
  }
  size_t faces = 0;
  for (auto _ : state) {
    faces = 0;
    for (const io::TileFiles& tile : in->layout.tiles) {
      Result<MeshSoup> soup = io::read_osgb_tile(tile.files.at(0), trusted);
      if (!soup) {
        state.SkipWithError(("tile " + tile.name + " cannot be read").c_str());
        return;
      }
      faces += soup->face_count();
    }
  }
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["faces_per_second"] =
      benchmark::Counter(static_cast<double>(faces) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate);
}
void BM_Read3dTiles(benchmark::State& s, const char* variant) {
  read_all(s, sets().dir / "3dtiles" / variant / "tileset.json", kFrame);
}

BENCHMARK(BM_ReadObj)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadOsgb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ReadOsgbWithoutTrial)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Read3dTiles, glb, "plain")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Read3dTiles, glb_meshopt, "meshopt")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Read3dTiles, glb_quantized_meshopt, "quantized")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Read3dTiles, glb_draco, "draco")->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Read3dTiles, b3dm, "b3dm")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
