cmake_minimum_required(VERSION 3.20)
project(neumann VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(NEU_ENABLE_EMBREE "Build the Embree adapter (yardstick and backend)" ON)
option(NEU_BUILD_TESTS "Build the GoogleTest suite" ON)
option(NEU_BUILD_BENCH "Build the benchmarks in bench/" ON)
# Batches of source files compiled as one (a unity build): the headers are parsed once per batch.
# The tests are batched by default; the libraries and the app only on request (the test command's
# sanitizer build asks), so that the optimised renderer's inlining never depends on the batching.
option(NEU_UNITY_TESTS "Compile each test binary's files in batches of NEU_UNITY_BATCH" ON)
option(NEU_UNITY_BUILD "Compile the libraries' and the app's files in batches too" OFF)
set(NEU_UNITY_BATCH 8 CACHE STRING "Files per batch of a unity build (0: a whole target in one)")
option(NEU_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(NEUMANN_FUZZ "Build the libFuzzer targets in tests/fuzz (clang only; implies ASan + UBSan)" OFF)
option(NEU_ENABLE_MPI "Build distributed rendering (mpirun -np N neumann render) when MPI is found" ON)
option(NEU_BUILD_PYTHON "Build the neumann Python module into build/python/ when pybind11 and the Python headers are found" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/warnings.cmake)
include(cmake/sanitizers.cmake)

# --fp-traps unmasks FE_INVALID, FE_DIVBYZERO and FE_OVERFLOW, which is sound only if the compiler
# raises no exception the source does not. GCC's default (-ftrapping-math) promises that; clang's
# default does not (it divides in unused vector lanes and turns quiet compares into signalling ones).
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  add_compile_options(-ffp-exception-behavior=maytrap)
endif()

find_package(Threads REQUIRED)
find_package(TBB REQUIRED)
find_package(OpenEXR REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json QUIET)
# The Mitsuba 3 importer (src/scene_file/mitsuba/) parses XML with pugixml: its CMake package,
# else pkg-config (Debian's libpugixml-dev ships both).
find_package(pugixml QUIET)
if(NOT TARGET pugixml::pugixml)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(PUGIXML REQUIRED IMPORTED_TARGET pugixml)
  add_library(pugixml::pugixml ALIAS PkgConfig::PUGIXML)
endif()
# The glTF importer (src/scene_file/gltf/) uses Debian's libtinygltf-dev, a shared library with
# its CMake package (so no TINYGLTF_IMPLEMENTATION here; README.Debian).
find_package(TinyGLTF REQUIRED)
# The live preview (src/preview/, `neumann render --serve`) serves HTTP with Debian's
# libcpp-httplib-dev, a shared library found through pkg-config; without it --serve is refused.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)
endif()
if(NOT HTTPLIB_FOUND)
  message(STATUS "cpp-httplib not found: neumann render --serve (the live preview) is left out")
endif()
if(NEU_ENABLE_EMBREE)
  find_package(embree 3 QUIET)
  if(NOT embree_FOUND)
    message(WARNING "Embree 3 not found: the embree backend and yardstick are disabled")
    set(NEU_ENABLE_EMBREE OFF)
  endif()
endif()

# Distributed rendering (src/distributed/, docs/distributed.md): MPI's C interface, when found.
set(NEU_HAVE_MPI OFF)
if(NEU_ENABLE_MPI)
  enable_language(C)  # FindMPI's C component compiles a C test program
  find_package(MPI COMPONENTS C QUIET)
  if(MPI_C_FOUND)
    set(NEU_HAVE_MPI ON)
  else()
    message(STATUS "MPI not found: neumann is built without distributed rendering")
  endif()
endif()

include(cmake/python.cmake)  # before src, which compiles the layers with -fPIC for the module

add_subdirectory(src)
if(NEU_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(python)
if(NEU_BUILD_TESTS OR NEUMANN_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(NEU_BUILD_BENCH)
  add_subdirectory(bench)
endif()
