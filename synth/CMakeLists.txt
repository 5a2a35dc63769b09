# synth: the synthetic photogrammetric district with exact ground truth. A module of its
# own because it is test data, not part of the method: demo, tests and benchmarks use it.
# CGAL is compiled only in triangulate_domain.cpp.
semanticmesh_module(synth
  src/wall_curve.cpp
  src/layout.cpp
  src/components_plan.cpp
  src/components.cpp
  src/texture_atlas.cpp
  src/facade_kind.cpp
  src/photogrammetric_sizing.cpp
  src/photogrammetric_wall.cpp
  src/tiles.cpp
  src/district.cpp
  src/facade_block.cpp
)
target_link_libraries(semanticmesh_synth
  PUBLIC semanticmesh::core
  PRIVATE semanticmesh::io semanticmesh::tiling TBB::tbb nlohmann_json::nlohmann_json)
semanticmesh_cgal_units(semanticmesh_synth src/triangulate_domain.cpp src/building_mesh.cpp)
