# pipeline: the command-line program (and later the flow graph, journal, report and the
# distributed driver). The only module that knows every other.
semanticmesh_module(pipeline
  src/cli.cpp
  src/command_info.cpp
  src/command_convert.cpp
  src/command_synth.cpp
  src/tileset_input.cpp
  src/command_split.cpp
  src/command_fuse.cpp
  src/journal.cpp
  src/progress.cpp
  src/run_report.cpp
  src/glb_output.cpp
  src/run_job.cpp
  src/command_run.cpp
)
target_link_libraries(semanticmesh_pipeline
  PUBLIC semanticmesh::core semanticmesh::tiling semanticmesh::fusion  # district_job.hpp's options
  PRIVATE semanticmesh::io semanticmesh::synth
          CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)

add_executable(semanticmesh src/main.cpp)
target_link_libraries(semanticmesh PRIVATE semanticmesh::pipeline)
semanticmesh_target_defaults(semanticmesh)
