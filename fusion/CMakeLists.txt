# fusion: the method of ../shared/design/method.md on one building. Knows no files.
# CGAL is compiled in embed.cpp (2D constrained triangulation), refine_strip.cpp (its
# Delaunay refinement, Mesh_2), fuser.cpp (AABB tree,
# Euler operations), patch.cpp (Surface_mesh traversal) and hausdorff.cpp (AABB trees).
semanticmesh_module(fusion
  src/pose.cpp
  src/quality.cpp
  src/parameterize.cpp
  src/deform.cpp
  src/patch.cpp
  src/surface_scale.cpp
  src/footprint.cpp
  src/plane2d.cpp
  src/option_names.cpp
  src/embed.cpp
  src/split_rim.cpp
  src/rigid_fit.cpp
  src/refine_strip.cpp
  src/photo_texture.cpp
  src/fuser.cpp
  src/fuse_building.cpp
  src/hausdorff.cpp
)
# mesh PRIVATE: fusion's own files compile CGAL; a user of fuser.hpp (which includes
# mesh.hpp) links the mesh library itself, or is a CGAL unit (semanticmesh_cgal_units).
target_link_libraries(semanticmesh_fusion PUBLIC semanticmesh::core)
target_link_libraries(semanticmesh_fusion PRIVATE semanticmesh::mesh Eigen3::Eigen)
