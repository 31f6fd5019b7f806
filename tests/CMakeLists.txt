# One test executable per file (fmt's helper style): every tests/<kind>/*_test.cpp becomes
# `<kind>_<name>`, linked against every molar library, GoogleTest and RapidCheck.
include(GoogleTest)

set(MOLAR_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})
get_filename_component(MOLAR_SHARED_DATA_DIR ${PROJECT_SOURCE_DIR}/../shared/data ABSOLUTE)

# Test files whose cases share an expensive fixture (the phantom's tooth mesh, built once per
# process and cached) run as one ctest test: one case per process meshed the phantom 16 times, 35–48 s
# each under ASan. GoogleTest's output still names every failing case.
set(MOLAR_ONE_PROCESS_TESTS unit_tooth_mesher)

function(molar_add_test_dir kind)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${kind}/*_test.cpp)
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "_test$" "" name ${name})
    set(target ${kind}_${name})
    add_executable(${target} ${src})
    target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
    target_link_libraries(${target} PRIVATE molar::all GTest::gtest GTest::gtest_main rapidcheck rapidcheck_gtest)
    target_compile_definitions(${target} PRIVATE
      MOLAR_TEST_DATA_DIR="${MOLAR_TEST_DATA_DIR}"
      MOLAR_SHARED_DATA_DIR="${MOLAR_SHARED_DATA_DIR}"
      MOLAR_BINARY="$<TARGET_FILE:molar>")
    if(target IN_LIST MOLAR_ONE_PROCESS_TESTS)
      add_test(NAME ${target} COMMAND ${target})
      set_tests_properties(${target} PROPERTIES LABELS ${kind})
    else()
      gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${kind})
    endif()
  endforeach()
endfunction()

molar_add_test_dir(unit)
molar_add_test_dir(property)
molar_add_test_dir(regression)
molar_add_test_dir(integration)

# The Mesh_3 reference's end-to-end test runs its program (experiments/CMakeLists.txt).
if(TARGET integration_mesh3_phantom AND TARGET molar-mesh3-phantom)
  target_compile_definitions(integration_mesh3_phantom PRIVATE
    MOLAR_MESH3_PHANTOM="$<TARGET_FILE:molar-mesh3-phantom>")
  add_dependencies(integration_mesh3_phantom molar-mesh3-phantom)
endif()
