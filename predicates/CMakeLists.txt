# molar::predicates — orient2d, incircle, orient3d, insphere in four backends.
molar_folder_library(predicates DEPS CGAL::CGAL Boost::headers nlohmann_json::nlohmann_json PkgConfig::GMP)
target_compile_definitions(molar_predicates PUBLIC MOLAR_STATS=$<BOOL:${MOLAR_STATS}>)
