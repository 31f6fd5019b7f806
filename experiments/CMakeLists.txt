# molar::experiments — input families (shared with tests), grid runner, records, benchmarks.
molar_folder_library(experiments DEPS molar::degeneracy molar::tooth)
# zlib writes the PNG failure maps (failure_map.cpp).
find_package(ZLIB REQUIRED)
target_link_libraries(molar_experiments PRIVATE ZLIB::ZLIB)
# oneTBB (Debian's libtbb-dev) for CGAL's Parallel_tag Delaunay_triangulation_3, the bench's parallel
# reference (delaunay_bench.cpp; CGAL::TBB_support defines CGAL_LINKED_WITH_TBB). Only the bench uses
# it: molar's own parallel insertion is std::thread. MOLAR_WITH_TBB=OFF (the clang+libc++ toolchain
# check: Debian's libtbb is built against libstdc++) leaves the CGAL side sequential.
option(MOLAR_WITH_TBB "CGAL's Parallel_tag triangulation in molar bench delaunay" ON)
if(MOLAR_WITH_TBB)
  find_package(TBB REQUIRED)
  include(CGAL_TBB_support)
  target_link_libraries(molar_experiments PRIVATE CGAL::TBB_support)
endif()
# toml++ (Debian's libtomlplusplus-dev) parses the grid configs, header-only in grid_config.cpp (so
# no toml++ ABI is linked: the libc++ toolchain build works too); RapidCheck's headers come with
# generators.hpp, whose plain-C++ clouds are the configs' `gen:` families.
pkg_check_modules(TOMLPLUSPLUS REQUIRED tomlplusplus>=3)
target_include_directories(molar_experiments PRIVATE ${TOMLPLUSPLUS_INCLUDE_DIRS})

# Google Benchmark targets (experiments/bench/*_benchmark.cpp → <name>_benchmark); run them from
# the build tree, e.g. build/release/experiments/predicates_benchmark --benchmark_filter=uniform.
if(MOLAR_BUILD_BENCHMARKS)
  file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*_benchmark.cpp)
  foreach(src ${benches})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE molar::all benchmark::benchmark)
  endforeach()
endif()

# CGAL Mesh_3's reference mesh of the phantom molar (mesh3_reference.hpp); not a Google Benchmark, so
# built whatever MOLAR_BUILD_BENCHMARKS says.
add_executable(molar-mesh3-phantom ${CMAKE_CURRENT_SOURCE_DIR}/bench/mesh3_phantom.cpp)
target_link_libraries(molar-mesh3-phantom PRIVATE molar::all CLI11::CLI11)

# Provenance of every run record: the commit and dirty flag of the tree at build time (refreshed at
# every build), compiler and flags.
set(build_info_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type_upper)
add_custom_target(molar_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${build_info_dir}/molar/experiments/provenance_info.hpp
          "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
          "-DFLAGS=${CMAKE_BUILD_TYPE}: ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${build_type_upper}} -ffp-contract=off$<$<BOOL:${MOLAR_SANITIZE}>: -fsanitize=address,undefined>"
          -P ${PROJECT_SOURCE_DIR}/cmake/WriteBuildInfo.cmake
  BYPRODUCTS ${build_info_dir}/molar/experiments/provenance_info.hpp
  VERBATIM)
add_dependencies(molar_experiments molar_build_info)
target_include_directories(molar_experiments PRIVATE ${build_info_dir})
