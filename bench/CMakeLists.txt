# Google Benchmark programs. tinyobjloader and assimp are peers measured here only.
find_package(tinyobjloader CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)

add_executable(bench_obj_parse obj_parse_bench.cpp)
target_link_libraries(bench_obj_parse PRIVATE
  semanticmesh::io benchmark::benchmark tinyobjloader::tinyobjloader assimp::assimp)
semanticmesh_target_defaults(bench_obj_parse)

add_executable(bench_synth synth_bench.cpp)
target_link_libraries(bench_synth PRIVATE semanticmesh::synth benchmark::benchmark)
semanticmesh_target_defaults(bench_synth)

add_executable(bench_run run_bench.cpp)
target_link_libraries(bench_run PRIVATE semanticmesh::pipeline semanticmesh::synth benchmark::benchmark)
semanticmesh_target_defaults(bench_run)
