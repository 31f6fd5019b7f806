# molar::io — point readers, mesh readers and writers, atomic writing, the canonical .tets form.
# pugixml parses .vtu (XML); zlib inflates compressed .vtu data (vtkZLibDataCompressor).
molar_folder_library(io DEPS molar::triangulation)
find_package(pugixml REQUIRED)
find_package(ZLIB REQUIRED)
target_link_libraries(molar_io PRIVATE pugixml::pugixml ZLIB::ZLIB)
