cmake_minimum_required(VERSION 3.25)
project(molar VERSION 0.1.0 LANGUAGES CXX)

# molar: robust-geometry testbed and multi-material tetrahedral mesher for teeth.
# One library per folder (molar::<folder>), one executable (apps/molar), tests per file.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# ccache (Debian's package, installed by scripts/setup) when present: CI and developers rebuild the
# same sources many times on 2 cores. Paths are hashed relative to the source tree (and the build
# directory is not hashed), so every clone of the repository shares the cache.
find_program(MOLAR_CCACHE ccache)
if(MOLAR_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} CCACHE_NOHASHDIR=true
      ${MOLAR_CCACHE})
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(MOLAR_STATS "Count predicate calls and the stage that answered them" ON)
option(MOLAR_WERROR "Treat warnings as errors" OFF)
option(MOLAR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(MOLAR_BUILD_TESTS "Build the test suite" ON)
option(MOLAR_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(MOLAR_FUZZ "Build the libFuzzer targets of tests/fuzz (clang only; scripts/fuzz --target)" OFF)

# Exact-arithmetic tricks (error-free transformations) need IEEE double rounding of every
# operation: no contraction into FMA, no reassociation, SSE2 rather than x87 extended precision.
add_compile_options(-ffp-contract=off -fno-fast-math -msse2 -mfpmath=sse -Wall -Wextra)
if(MOLAR_WERROR)
  add_compile_options(-Werror)
endif()
if(MOLAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(MOLAR_FUZZ)
  # Coverage instrumentation for everything the fuzz targets link; libFuzzer's main is linked
  # into the targets only (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Boost 1.74 REQUIRED)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GMP REQUIRED IMPORTED_TARGET gmp gmpxx)
if(MOLAR_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(rapidcheck REQUIRED)
endif()
if(MOLAR_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# CGAL's default build type handling must not override ours.
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(MolarLibrary)

add_subdirectory(predicates)
add_subdirectory(triangulation)
add_subdirectory(io)
add_subdirectory(degeneracy)
add_subdirectory(tooth)
add_subdirectory(experiments)

# Everything at once, for tests and tools.
add_library(molar_all INTERFACE)
add_library(molar::all ALIAS molar_all)
target_link_libraries(molar_all INTERFACE molar::predicates molar::triangulation molar::io molar::degeneracy
  molar::tooth molar::experiments)

add_subdirectory(apps)

if(MOLAR_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MOLAR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
