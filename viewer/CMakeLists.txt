# viewer: `semanticmesh view`'s web server (cpp-httplib on 127.0.0.1) and its page
# (viewer/page/, compiled into the program by cmake/EmbedFiles.cmake); the CesiumJS build
# it uses is served from the npm package scripts/setup installs (or --cesium).
semanticmesh_module(viewer
  src/http_files.cpp
  src/server.cpp
)
target_link_libraries(semanticmesh_viewer PUBLIC semanticmesh::core PRIVATE PkgConfig::HTTPLIB)

file(GLOB viewer_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/page/*)
list(SORT viewer_files)
if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/page/index.html)
  message(FATAL_ERROR "viewer/page/index.html is missing: the viewer's page is part of "
                      "the source tree")
endif()
string(REPLACE ";" "|" viewer_list "${viewer_files}")
set(viewer_cpp ${CMAKE_CURRENT_BINARY_DIR}/viewer_files.cpp)
add_custom_command(OUTPUT ${viewer_cpp}
  COMMAND ${CMAKE_COMMAND} -DOUT=${viewer_cpp} -DFILES=${viewer_list}
          -DNAMESPACE=semanticmesh::viewer -P ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${viewer_files} ${CMAKE_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the viewer's page" VERBATIM)
target_sources(semanticmesh_viewer PRIVATE ${viewer_cpp})
