# molar::experiments — input families (shared with tests), grid runner, records, benchmarks.
molar_folder_library(experiments DEPS molar::degeneracy molar::tooth)
