# molar_folder_library(<folder> DEPS ...): the library of one top-level folder, molar::<folder>,
# built from <folder>/src/*.cpp with public headers in <folder>/include. A folder without sources
# yet is an interface library, so the tree builds at every step.
function(molar_folder_library folder)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  set(target molar_${folder})
  if(sources)
    add_library(${target} ${sources})
    target_include_directories(${target} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} PUBLIC ${ARG_DEPS})
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${target} INTERFACE ${ARG_DEPS})
  endif()
  add_library(molar::${folder} ALIAS ${target})
endfunction()
