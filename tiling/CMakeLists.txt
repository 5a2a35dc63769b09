# tiling: everything about space (CRS transforms, frames, footprints, splitting tiles into
# buildings and welding them). Knows no files: the caller reads tiles and hands them in.
# GDAL, GeographicLib and Boost.Geometry stay out of its public headers.
semanticmesh_module(tiling
  src/geodesy.cpp
  src/vertical_datum.cpp
  src/enu_anchor.cpp
  src/tile_tree.cpp
  src/lod_simplify.cpp
  src/footprint_index.cpp
  src/seam_weld.cpp
  src/split.cpp
  src/tile_grid.cpp
  src/utm_zone.cpp
)
target_link_libraries(semanticmesh_tiling
  PUBLIC semanticmesh::core
  PRIVATE GDAL::GDAL ${GeographicLib_LIBRARIES} meshoptimizer::meshoptimizer)
target_include_directories(semanticmesh_tiling PRIVATE ${GeographicLib_INCLUDE_DIRS})
