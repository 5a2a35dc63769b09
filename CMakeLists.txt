cmake_minimum_required(VERSION 3.25)
project(SemanticMesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SEMANTICMESH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SEMANTICMESH_BUILD_BENCH "Build the Google Benchmark programs" ON)
# The evaluation harness (eval/: `compare` and the peer baselines, which need OpenVDB).
# OFF builds the program, its tests and benchmarks without it (no `compare`, no peers).
option(SEMANTICMESH_EVAL "Build eval/ (`compare`, the baselines; needs OpenVDB)" ON)
# AddressSanitizer + UndefinedBehaviorSanitizer on everything of ours (modules, tests, the
# program); `scripts/test --sanitize` builds this into build-sanitize/. Any UB is fatal.
option(SEMANTICMESH_SANITIZE "Build with -fsanitize=address,undefined" OFF)
# -Wno-maybe-uninitialized: the instrumentation changes what GCC inlines, and GCC 12 then
# warns falsely inside CGAL (Epic_converter's default Segment_2); the normal build keeps it.
if(SEMANTICMESH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
  add_link_options(-fsanitize=address,undefined)
endif()

# libFuzzer targets for io's parsers (tests/fuzz; scripts/fuzz builds them into
# build-fuzz/): clang only; core and io instrumented, nothing else of the tree built.
option(SEMANTICMESH_FUZZ "Build only core, io and the libFuzzer targets (clang)" OFF)
if(SEMANTICMESH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SEMANTICMESH_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_CXX_COMPILER=clang++, or run scripts/fuzz")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake /usr/share/cmake/geographiclib)
include(SemanticMeshModule)

# Every dependency comes from a Debian package (scripts/setup installs them).
# CGAL's own compiler flags (-frounding-math) are needed only where CGAL is compiled.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL 5.5 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(GDAL CONFIG REQUIRED)
find_package(PROJ CONFIG REQUIRED)
find_package(GeographicLib REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
# 3D Tiles input: Draco- and meshopt-compressed glTF, WebP textures (io only).
find_package(draco CONFIG REQUIRED)
find_package(meshoptimizer CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(FastFloat CONFIG REQUIRED)
# OSGB tiles (io): osg and osgDB; CMake's own FindOpenSceneGraph (Debian ships no config).
find_package(OpenSceneGraph 3.6 REQUIRED COMPONENTS osgDB)
# Optional: MPI (Debian's Open MPI, from scripts/setup) for `semanticmesh run --mpi`:
# SEMANTICMESH_MPI AUTO (default: when one is found), ON (required) or OFF. Its C API from
# C++ (the CXX component of a C++-only project, without MPI's C++ bindings).
set(SEMANTICMESH_MPI AUTO CACHE STRING "Build `run --mpi`: AUTO (when MPI is found), ON, OFF")
set_property(CACHE SEMANTICMESH_MPI PROPERTY STRINGS AUTO ON OFF)
set(SEMANTICMESH_WITH_MPI OFF)
if(SEMANTICMESH_MPI)  # AUTO or ON (AUTO is a true value to CMake)
  set(MPI_CXX_SKIP_MPICXX ON)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(SEMANTICMESH_WITH_MPI ON)
  elseif(NOT SEMANTICMESH_MPI STREQUAL "AUTO")
    message(FATAL_ERROR "SEMANTICMESH_MPI is ON but CMake found no MPI (scripts/setup installs "
                        "Open MPI); configure with -DSEMANTICMESH_MPI=AUTO or OFF")
  endif()
endif()
message(STATUS "run --mpi: ${SEMANTICMESH_WITH_MPI}")

# The modules, each a library of its own, in dependency order (each knows only those above
# it; docs/architecture.md draws the graph): core (and core/mesh, the CGAL mesh); io (file
# formats); tiling; fusion (the method; knows no files); synth (the synthetic district);
# pipeline (the jobs; prints nothing); eval (compare and the baselines; optional); viewer
# (view's server and page); app (the command line, the only one that prints).
add_subdirectory(core)
add_subdirectory(io)
if(SEMANTICMESH_FUZZ)
  add_subdirectory(tests/fuzz)
  return()  # the fuzz build is core, io and the fuzz targets only
endif()
add_subdirectory(tiling)
add_subdirectory(fusion)
add_subdirectory(synth)
add_subdirectory(pipeline)
if(SEMANTICMESH_EVAL)
  add_subdirectory(eval)
endif()
# cpp-httplib (`semanticmesh view`'s server): Debian ships it as a library with a .pc file.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_subdirectory(viewer)
add_subdirectory(app)

if(SEMANTICMESH_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SEMANTICMESH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
