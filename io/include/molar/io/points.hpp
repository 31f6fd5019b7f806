#pragma once
/// \file points.hpp
/// Point readers and the `.xyz` writer. Readers reject malformed input with an InputError that
/// names the file and line.
///
/// Formats, and the per-point attributes each carries (PointSet::labels, PointSet::steiner):
/// - `.xyz`: x y z per line, `#` comments. A first line holding one integer is the point count
///   (CGAL's XYZ); the file must then hold that many points. If the first point line has exactly 4
///   columns, the 4th is an integer label on every line (a non-integer is an error naming the
///   line); with 5 or more columns (normals, colours) those after z are ignored.
/// - TetGen `.node`: attributes named by molar's comment line "# molar point attributes: label
///   steiner"; without it, the first attribute is the label if it is an integer on every point,
///   else the boundary marker is (other real attributes are ignored).
/// - `.off` (vertices only) and `.ply` (ASCII and binary little/big endian): vertex properties
///   `label` and `steiner` are read when present.
/// Any of them may start with a UTF-8 byte order mark. Decimals below the smallest subnormal double
/// are read as 0 and counted in the ReadReport; decimals beyond the largest double are an error.
#include <filesystem>
#include <string_view>

#include "molar/io/error.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::io {

using triangulation::PointSet;

/// Reads a point set by extension. Non-finite coordinates are an InputError.
PointSet read_points(const std::filesystem::path& file, ReadReport* report = nullptr);

/// The same readers over bytes already in memory, so they can be called (and fuzzed) without a
/// file. `name` is used only in error messages; `format` is the extension with or without its dot,
/// any case ("ply", ".PLY"): xyz, node, off, ply.
PointSet read_points_from_buffer(std::string_view name, std::string_view bytes, std::string_view format,
                                 ReadReport* report = nullptr);

/// Writes `.xyz` points (one point a line, full precision, round-trips exactly), with labels as a
/// 4th column when the points have labels. `.xyz` has no place for Steiner flags.
void write_points(const std::filesystem::path& file, const PointSet& points);

}  // namespace molar::io
