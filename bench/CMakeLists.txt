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

# bench_run runs the semanticmesh program beside it (build/bin) as a child process.
add_executable(bench_run run_bench.cpp)
target_link_libraries(bench_run PRIVATE semanticmesh::synth benchmark::benchmark)
add_dependencies(bench_run semanticmesh)
semanticmesh_target_defaults(bench_run)

# Fusion per component, the figure-15 series, the method's steps alone and the peers.
# fusion/src is on the include path for patch.hpp only: step 3 is internal to fusion.
add_executable(bench_fusion fusion_bench.cpp)
target_link_libraries(bench_fusion PRIVATE
  semanticmesh::fusion semanticmesh::mesh semanticmesh::synth semanticmesh::io
  benchmark::benchmark)
if(SEMANTICMESH_EVAL)  # the peers' benchmarks
  target_link_libraries(bench_fusion PRIVATE semanticmesh::baselines)
  target_compile_definitions(bench_fusion PRIVATE SEMANTICMESH_HAVE_EVAL)
endif()
target_include_directories(bench_fusion PRIVATE ${CMAKE_SOURCE_DIR}/fusion/src)
# BM_FuseSceauxDense reads ../shared/data (skipped without it) and tests/data's placements.
target_compile_definitions(bench_fusion PRIVATE SEMANTICMESH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semanticmesh_target_defaults(bench_fusion)

# Tile set reading per format (OBJ, OSGB, 3D Tiles variants). Its sets are written by the
# test fixtures' scripts (osgconv, the npm tools) and tiles3d_fixture (tests/: so only
# with the tests built); it reads through pipeline's internal read_tile, as `run` does.
if(TARGET tiles3d_fixture)
  add_executable(bench_tile_read tile_read_bench.cpp)
  target_link_libraries(bench_tile_read PRIVATE
    semanticmesh::pipeline semanticmesh::synth semanticmesh::io benchmark::benchmark)
  target_include_directories(bench_tile_read PRIVATE ${CMAKE_SOURCE_DIR}/pipeline/src)
  target_compile_definitions(bench_tile_read PRIVATE
    SEMANTICMESH_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    SEMANTICMESH_TILES3D_FIXTURE="$<TARGET_FILE:tiles3d_fixture>")
  add_dependencies(bench_tile_read tiles3d_fixture)
  semanticmesh_target_defaults(bench_tile_read)
endif()
