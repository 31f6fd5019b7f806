# The `molar` command line: one subcommand per job, one source file per subcommand.
file(GLOB molar_app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_executable(molar ${molar_app_sources})
target_link_libraries(molar PRIVATE molar::all CLI11::CLI11)
