# molar::experiments — input families (shared with tests), grid runner, records, benchmarks.
molar_folder_library(experiments DEPS molar::degeneracy molar::tooth)
# zlib writes the PNG failure maps (failure_map.cpp).
find_package(ZLIB REQUIRED)
target_link_libraries(molar_experiments PRIVATE ZLIB::ZLIB)
