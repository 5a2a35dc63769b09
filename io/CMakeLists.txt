# io: file formats, nothing else. CGAL is compiled only in ply_off.cpp (its readers).
semanticmesh_module(io
  src/file_bytes.cpp
  src/polygon_triangulation.cpp
  src/obj_reader.cpp
  src/obj_writer.cpp
  src/mtl.cpp
  src/ply_off.cpp
  src/mesh_file.cpp
)
target_link_libraries(semanticmesh_io
  PUBLIC semanticmesh::core
  PRIVATE FastFloat::fast_float)
