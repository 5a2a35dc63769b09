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
  src/command_run.cpp
  src/blocks.cpp
  src/parts.cpp
  src/command_merge.cpp
)
target_link_libraries(semanticmesh_pipeline
  PUBLIC semanticmesh::core semanticmesh::tiling semanticmesh::fusion  # district_job.hpp's options
  PRIVATE semanticmesh::io semanticmesh::synth semanticmesh::baselines
          CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb)

# `run --mpi` (mpi_driver.cpp), when the top level found MPI (SEMANTICMESH_MPI).
if(SEMANTICMESH_WITH_MPI)
  target_sources(semanticmesh_pipeline PRIVATE src/mpi_driver.cpp)
  target_link_libraries(semanticmesh_pipeline PRIVATE MPI::MPI_CXX)
  target_compile_definitions(semanticmesh_pipeline PRIVATE SEMANTICMESH_HAVE_MPI)
endif()

add_executable(semanticmesh src/main.cpp)
target_link_libraries(semanticmesh PRIVATE semanticmesh::pipeline)
semanticmesh_target_defaults(semanticmesh)
