# core: the types every module shares. CGAL is compiled only in mesh.cpp, repair.cpp and
# geometry_checks.cpp; mesh.hpp is the one public header that includes it.
semanticmesh_module(core
  src/diagnostics.cpp
  src/semantic.cpp
  src/text.cpp
  src/frame.cpp
  src/mesh_soup.cpp
  src/soup_edit.cpp
  src/footprint.cpp
  src/geometry.cpp
  src/topology.cpp
  src/mesh.cpp
  src/repair.cpp
  src/geometry_checks.cpp
)
target_link_libraries(semanticmesh_core
  PUBLIC CGAL::CGAL
  PRIVATE FastFloat::fast_float)
