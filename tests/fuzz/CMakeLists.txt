# libFuzzer targets, one per reader (points: xyz node off ply; meshes: vtu msh mesh; tooth: the
# slice JSON and the closed surfaces, stl off ply). Configured
# only with -DMOLAR_FUZZ=ON and clang, which scripts/fuzz --target NAME does in its own build
# directory; the default build never sees them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "MOLAR_FUZZ needs clang (libFuzzer): configure with CXX=clang++-14")
endif()
foreach(format xyz node off ply vtu msh mesh)
  add_executable(fuzz_read_${format} read_${format}_fuzz.cpp)
  target_link_libraries(fuzz_read_${format} PRIVATE molar::io)
  target_link_options(fuzz_read_${format} PRIVATE -fsanitize=fuzzer)
endforeach()
foreach(target slices surface_stl surface_off surface_ply)
  add_executable(fuzz_read_${target} read_${target}_fuzz.cpp)
  target_link_libraries(fuzz_read_${target} PRIVATE molar::tooth)
  target_link_options(fuzz_read_${target} PRIVATE -fsanitize=fuzzer)
endforeach()
