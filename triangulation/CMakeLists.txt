# molar::triangulation — TetMesh, the Watson core, spatial sort, exact checker, mesh I/O.
molar_folder_library(triangulation DEPS molar::predicates)
