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

# semanticmesh_cgal_units(TARGET FILES...): the files of TARGET that include CGAL headers
# (directly, or through semanticmesh/mesh/*.hpp, fusion/fuser.hpp and the headers that
# include them), compiled as an object library of their own that links the mesh library:
# CGAL's flags (-frounding-math, which slows the floating-point code around it) reach these
# files only, not the target's others. The files see the target's include directories,
# definitions and options (its system include directories as plain -I); the target links
# what they need.
# semanticmesh_mesh_headers(TARGET): the mesh library's CGAL-free headers (repair.hpp,
# geometry_checks.hpp) for a target that calls them but compiles no CGAL itself (mesh.hpp
# refuses to compile there: SEMANTICMESH_CGAL_FLAGS comes only with the library).
function(semanticmesh_mesh_headers target)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR}/core/mesh/include)
  target_link_libraries(${target} PRIVATE $<LINK_ONLY:semanticmesh::mesh>)
endfunction()

function(semanticmesh_cgal_units target)
  set(units ${target}_cgal_units)
  add_library(${units} OBJECT ${ARGN})
  target_include_directories(${units} PRIVATE
    $<TARGET_PROPERTY:${target},INCLUDE_DIRECTORIES>)
  target_compile_definitions(${units} PRIVATE
    $<TARGET_PROPERTY:${target},COMPILE_DEFINITIONS>)
  target_compile_options(${units} PRIVATE $<TARGET_PROPERTY:${target},COMPILE_OPTIONS>)
  target_link_libraries(${units} PRIVATE semanticmesh::mesh)
  semanticmesh_target_defaults(${units})
  target_sources(${target} PRIVATE $<TARGET_OBJECTS:${units}>)
  target_link_libraries(${target} PRIVATE $<LINK_ONLY:semanticmesh::mesh>)
endfunction()
