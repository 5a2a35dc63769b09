# eval: the evaluation harness - `compare` runs our method, its ablations and the peer
# methods of the paper's section 4.4 (eval/baselines/) on one building and measures them
# all by the same rules. Optional (SEMANTICMESH_EVAL): the rest builds without OpenVDB.
add_subdirectory(baselines)
semanticmesh_module(eval
  src/compare.cpp
)
target_link_libraries(semanticmesh_eval
  PUBLIC semanticmesh::core semanticmesh::pipeline  # compare.hpp: pipeline's BuildingInput
  PRIVATE semanticmesh::mesh semanticmesh::fusion semanticmesh::baselines)
