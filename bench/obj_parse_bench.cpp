// OBJ parsing throughput (MB/s) on a generated multi-MB textured OBJ, side by side with
// tinyobjloader, assimp and plain reading of the bytes, in one run. The hand-written
// parser earns its place only while it is >= 3x faster than tinyobjloader here.
//
//   build/bin/bench_obj_parse [--benchmark_filter=...]
//   SEMANTICMESH_BENCH_GRID=800 build/bin/bench_obj_parse   (a larger file)

#include <assimp/scene.h>
#include <benchmark/benchmark.h>
#include <tiny_obj_loader.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "semanticmesh/io/obj.hpp"

namespace {

namespace fs = std::filesystem;

// A textured photogrammetry-like tile: a noisy height field with 6-decimal coordinates
// (as exporters write them), one texture coordinate per vertex, one material.
struct Sample {
  fs::path obj;
  size_t bytes = 0;
  size_t faces = 0;
};

const Sample& sample() {
  static const Sample s = [] {
    const char* env = std::getenv("SEMANTICMESH_BENCH_GRID");
    const int n = env ? std::max(10, std::atoi(env)) : 400;
    const fs::path dir =
        fs::temp_directory_path() / ("semanticmesh-bench-obj-" + std::to_string(n));
    fs::create_directories(dir);
    Sample out;
    out.obj = dir / "tile.obj";
    std::FILE* f = std::fopen(out.obj.c_str(), "wb");
    std::FILE* m = std::fopen((dir / "tile.mtl").c_str(), "wb");
    if (!f || !m) std::abort();
    std::fputs("newmtl tile\nKd 1 1 1\nmap_Kd tile.jpg\n", m);
    std::fclose(m);
    std::fputs("mtllib tile.mtl\n", f);
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> noise(-0.05, 0.05);
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i) {
        std::fprintf(f, "v %.6f %.6f %.6f\n", 381234.0 + i * 0.25 + noise(rng),
                     3456789.0 + j * 0.25 + noise(rng), 12.0 + 3 * std::sin(i * 0.05) + noise(rng));
      }
    }
    for (int j = 0; j <= n; ++j) {
      for (int i = 0; i <= n; ++i)
        std::fprintf(f, "vt %.6f %.6f\n", double(i) / n, double(j) / n);
    }
    std::fputs("usemtl tile\n", f);
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
        std::fprintf(f, "f %d/%d %d/%d %d/%d\nf %d/%d %d/%d %d/%d\n", a, a, b, b, c, c, a, a, c, c,
                     d, d);
        out.faces += 2;
      }
    }
    std::fclose(f);
    out.bytes = fs::file_size(out.obj);
    return out;
  }();
  return s;
}

void finish(benchmark::State& state) {
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * sample().bytes));
  state.counters["MB"] = static_cast<double>(sample().bytes) / 1e6;
}

void BM_ReadBytesOnly(benchmark::State& state) {
  for (auto _ : state) {
    std::ifstream in(sample().obj, std::ios::binary);
    std::string bytes(sample().bytes, '\0');
    in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    benchmark::DoNotOptimize(bytes.data());
  }
  finish(state);
}

void BM_SemanticMesh(benchmark::State& state) {
  for (auto _ : state) {
    auto soup = semanticmesh::io::read_obj(sample().obj);
    if (!soup || soup->triangles.size() != sample().faces) state.SkipWithError("parse failed");
    benchmark::DoNotOptimize(soup);
  }
  finish(state);
}

void BM_TinyObjLoader(benchmark::State& state) {
  for (auto _ : state) {
    tinyobj::ObjReader reader;
    tinyobj::ObjReaderConfig config;
    config.triangulate = true;
    if (!reader.ParseFromFile(sample().obj.string(), config)) state.SkipWithError("parse failed");
    benchmark::DoNotOptimize(reader.GetShapes().data());
  }
  finish(state);
}

void BM_Assimp(benchmark::State& state) {
  for (auto _ : state) {
    Assimp::Importer importer;
    const aiScene* scene = importer.ReadFile(sample().obj.string(), 0);
    if (!scene) state.SkipWithError("parse failed");
    benchmark::DoNotOptimize(scene);
  }
  finish(state);
}

BENCHMARK(BM_ReadBytesOnly)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_SemanticMesh)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_TinyObjLoader)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(BM_Assimp)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
