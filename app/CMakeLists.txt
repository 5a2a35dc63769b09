# app: the command-line program `semanticmesh` - one file per command with its options
# (CLI11), printing what the libraries return and turning it into exit codes.
semanticmesh_module(app
  src/cli.cpp
  src/command_info.cpp
  src/command_convert.cpp
  src/command_synth.cpp
  src/tileset_options.cpp
  src/tileset_info.cpp
  src/command_split.cpp
  src/command_run.cpp
  src/command_merge.cpp
  src/command_view.cpp
  src/job_printer.cpp
)
target_link_libraries(semanticmesh_app
  PRIVATE semanticmesh::core semanticmesh::io semanticmesh::tiling semanticmesh::fusion
          semanticmesh::synth semanticmesh::pipeline semanticmesh::viewer
          CLI11::CLI11 nlohmann_json::nlohmann_json)
# The commands that hold a building's CGAL mesh (building_input.hpp).
set(app_cgal_units src/building_options.cpp src/command_fuse.cpp)
if(SEMANTICMESH_EVAL)
  list(APPEND app_cgal_units src/command_compare.cpp)
  target_link_libraries(semanticmesh_app PRIVATE semanticmesh::eval)
  target_compile_definitions(semanticmesh_app PRIVATE SEMANTICMESH_HAVE_EVAL)
endif()
semanticmesh_cgal_units(semanticmesh_app ${app_cgal_units})
semanticmesh_mesh_headers(semanticmesh_app)  # info's checks, convert's repair

set(SEMANTICMESH_CESIUM_DIR ${CMAKE_SOURCE_DIR}/tools/node_modules/cesium/Build/Cesium
    CACHE PATH "The CesiumJS build `semanticmesh view` serves (default: scripts/setup's)")
set_property(SOURCE src/command_view.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             SEMANTICMESH_CESIUM_DIR="${SEMANTICMESH_CESIUM_DIR}")

add_executable(semanticmesh src/main.cpp)
target_link_libraries(semanticmesh PRIVATE semanticmesh::app)
semanticmesh_target_defaults(semanticmesh)
