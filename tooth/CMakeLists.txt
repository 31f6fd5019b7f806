# molar::tooth — slices and contours, the phantom molar, STL slicing, B-splines, labelling, FEM exports.
molar_folder_library(tooth DEPS molar::degeneracy molar::io Eigen3::Eigen)
# CGAL 5.5's Arrangement_2 iterators (Arrangement_2_iterators.h:340, reached through the
# Boolean_set_operations_2 of the tissue conversion) static_cast a record to a derived type it is
# not, which UBSan's vptr check stops on. The cast is CGAL's; every other check stays on here.
if(MOLAR_SANITIZE)
  set_source_files_properties(src/tissue_convention.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=vptr)
endif()
