# mesh: the CGAL halfedge mesh (Surface_mesh with texture coordinates, materials and
# groups), building it from a soup and back, repairing a soup into a polygon mesh, and the
# exact geometric checks. The one library that links CGAL PUBLIC: its -frounding-math
# reaches only what links it, not core's other users.
semanticmesh_module(mesh
  src/mesh.cpp
  src/repair.cpp
  src/geometry_checks.cpp
)
target_link_libraries(semanticmesh_mesh PUBLIC semanticmesh::core CGAL::CGAL)
# Comes with CGAL's flags to whatever links this library; mesh.hpp refuses to compile
# without it.
target_compile_definitions(semanticmesh_mesh PUBLIC SEMANTICMESH_CGAL_FLAGS)
