# molar::tooth — slices and contours, the phantom molar, STL slicing, B-splines, labelling, FEM exports.
molar_folder_library(tooth DEPS molar::degeneracy molar::io Eigen3::Eigen)
