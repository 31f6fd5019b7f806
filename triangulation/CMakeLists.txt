# molar::triangulation — TetMesh, the Watson core, spatial sort, exact checker. (File formats: io/.)
molar_folder_library(triangulation DEPS molar::predicates)
