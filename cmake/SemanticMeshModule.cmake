# semanticmesh_module(NAME SOURCES ...): one library per top-level folder, with its
# public headers in NAME/include/semanticmesh/NAME and its sources in NAME/src.
# Our own code builds warning-free with -Wall -Wextra (-Werror is left to developers:
# a new compiler's new warning must not break a user's build).
# -Wshadow=local is GCC's (clang has no locals-only form; the fuzz build uses clang).
set(SEMANTICMESH_WARNINGS -Wall -Wextra -Wpedantic $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>
    -Wnon-virtual-dtor)

function(semanticmesh_target_defaults target)
  target_compile_options(${target} PRIVATE ${SEMANTICMESH_WARNINGS})
endfunction()

function(semanticmesh_module name)
  add_library(semanticmesh_${name} ${ARGN})
  add_library(semanticmesh::${name} ALIAS semanticmesh_${name})
  target_include_directories(semanticmesh_${name} PUBLIC
    ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_include_directories(semanticmesh_${name} PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
  semanticmesh_target_defaults(semanticmesh_${name})
endfunction()
