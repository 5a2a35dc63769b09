# core: the types every module shares, CGAL-free; the CGAL mesh is core/mesh/ (the mesh
# library), so that what needs no CGAL is compiled without its flags.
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
)
target_link_libraries(semanticmesh_core PRIVATE FastFloat::fast_float)
add_subdirectory(mesh)
