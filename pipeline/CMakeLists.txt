# pipeline: the command-line program, the district job's flow graph, journal and report,
# and its drivers for many machines (shards, merge, MPI). The only module that knows every
# other.
semanticmesh_module(pipeline
  src/cli.cpp
  src/command_info.cpp
  src/command_convert.cpp
  src/command_synth.cpp
  src/tileset_input.cpp
  src/command_split.cpp
  src/building_input.cpp
  src/command_fuse.cpp
  src/compare.cpp
  src/command_compare.cpp
  src/journal.cpp
  src/progress.cpp
  src/run_report.cpp
  src/glb_output.cpp
  src/run_job.cpp
  src/inputs_meet.cpp
  src/out_lock.cpp
  src/command_run.cpp
  src/blocks.cpp
  src/parts.cpp
  src/command_merge.cpp
  src/command_view.cpp
  src/http_files.cpp
)
target_link_libraries(semanticmesh_pipeline
  PUBLIC semanticmesh::core semanticmesh::tiling semanticmesh::fusion  # district_job.hpp's options
  PRIVATE semanticmesh::io semanticmesh::synth semanticmesh::baselines
          CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb PkgConfig::HTTPLIB)

# `view`: the viewer's page (pipeline/viewer/) compiled into the program; the CesiumJS
# build it uses is served from the npm package scripts/setup installs (or --cesium).
file(GLOB viewer_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/*)
list(SORT viewer_files)
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/index.html)
  message(FATAL_ERROR "pipeline/viewer/index.html is missing: the viewer's page is part of "
                      "the source tree")
endif()
string(REPLACE ";" "|" viewer_list "${viewer_files}")
set(viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_files.cpp)
add_custom_command(OUTPUT ${viewer_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${viewer_cpp} -DFILES=${viewer_list}
          -DNAMESPACE=semanticmesh::pipeline -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${viewer_files} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the viewer's page" VERBATIM)
target_sources(semanticmesh_pipeline PRIVATE ${viewer_cpp})
set(SEMANTICMESH_CESIUM_DIR ${CMAKE_SOURCE_DIR}/tools/node_modules/cesium/Build/Cesium
    CACHE PATH "The CesiumJS build `semanticmesh view` serves (default: scripts/setup's)")
set_property(SOURCE src/command_view.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SEMANTICMESH_CESIUM_DIR="${SEMANTICMESH_CESIUM_DIR}")

# `run --mpi` (mpi_driver.cpp), when the top level found MPI (SEMANTICMESH_MPI).
if(SEMANTICMESH_WITH_MPI)
  target_sources(semanticmesh_pipeline PRIVATE src/mpi_driver.cpp)
  target_link_libraries(semanticmesh_pipeline PRIVATE MPI::MPI_CXX)
  target_compile_definitions(semanticmesh_pipeline PRIVATE SEMANTICMESH_HAVE_MPI)
endif()

add_executable(semanticmesh src/main.cpp)
target_link_libraries(semanticmesh PRIVATE semanticmesh::pipeline)
semanticmesh_target_defaults(semanticmesh)
