# io: file formats, nothing else. CGAL is compiled only in ply_off.cpp (its readers),
# GDAL only in footprints.cpp, stb only in stb_impl.cpp and jpeg.cpp, nlohmann-json only
# in the JSON formats' .cpp files.
semanticmesh_module(io
  src/file_bytes.cpp
  src/text_file.cpp
  src/polygon_triangulation.cpp
  src/obj_reader.cpp
  src/obj_bounds.cpp
  src/obj_writer.cpp
  src/mtl.cpp
  src/ply_off.cpp
  src/mesh_file.cpp
  src/tileset_metadata.cpp
  src/tileset.cpp
  src/json_file.cpp
  src/placements.cpp
  src/footprints.cpp
  src/stb_impl.cpp
  src/jpeg.cpp
  src/component_library.cpp
)
target_link_libraries(semanticmesh_io
  PUBLIC semanticmesh::core
  PRIVATE FastFloat::fast_float GDAL::GDAL nlohmann_json::nlohmann_json)
