# baselines: the peer methods the paper compares against (method.md, section 4.4), for the
# benchmarks and `compare`: an exact mesh Boolean (CGAL corefinement over Epeck, compiled
# only in boolean.cpp) and level-set CSG (OpenVDB, compiled only in voxel.cpp). Knows no
# files; poses components with fusion's pose_from_placement.

# OpenVDB by hand: Debian's FindOpenVDB.cmake (/usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
# insists on Boost.Iostreams' CMake config, which libopenvdb-dev does not pull in, and
# swaps in its own FindTBB. We use no OpenVDB file I/O, so the library, its headers and
# the dependencies its headers need (TBB, Imath's half) are all it takes; libopenvdb.so
# names its own private dependencies (blosc, zlib, Boost.Iostreams).
find_path(OPENVDB_INCLUDE_DIR openvdb/openvdb.h REQUIRED)
find_library(OPENVDB_LIBRARY openvdb REQUIRED)
find_package(Imath CONFIG REQUIRED)
find_package(Threads REQUIRED)
if(NOT TARGET OpenVDB::openvdb)
  add_library(OpenVDB::openvdb UNKNOWN IMPORTED)
  set_target_properties(OpenVDB::openvdb PROPERTIES
    IMPORTED_LOCATION ${OPENVDB_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${OPENVDB_INCLUDE_DIR}
    INTERFACE_LINK_LIBRARIES "TBB::tbb;Imath::Imath;Threads::Threads")
endif()

semanticmesh_module(baselines
  src/solid.cpp
  src/boolean.cpp
  src/voxel.cpp
)
target_link_libraries(semanticmesh_baselines
  PUBLIC semanticmesh::core semanticmesh::mesh semanticmesh::fusion
  PRIVATE OpenVDB::openvdb)
