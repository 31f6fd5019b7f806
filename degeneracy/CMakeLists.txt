# molar::degeneracy — the degeneracy strategies, one file each, and the backend × strategy registry.
molar_folder_library(degeneracy DEPS molar::triangulation)
