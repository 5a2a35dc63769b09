# tiling: everything about space (CRS transforms, frames; later: tile sets, footprints,
# splitting and welding). GDAL and GeographicLib stay out of its public headers.
semanticmesh_module(tiling
  src/geodesy.cpp
)
target_link_libraries(semanticmesh_tiling
  PUBLIC semanticmesh::core
  PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES})
target_include_directories(semanticmesh_tiling PRIVATE ${GeographicLib_INCLUDE_DIRS})
