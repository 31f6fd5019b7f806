#pragma once
/// \file points.hpp
/// Point readers and the `.xyz` writer. Readers reject malformed input with an InputError that
/// names the file and line.
///
/// Formats: `.xyz` (x y z per line, `#` comments, extra columns ignored), TetGen `.node`, `.off`
/// and `.ply` (ASCII and binary little/big endian; vertices only).
#include <filesystem>
#include <string_view>

#include "molar/io/error.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::io {

using triangulation::PointSet;

/// Reads a point set by extension. Non-finite coordinates are an InputError.
PointSet read_points(const std::filesystem::path& file);

/// The same readers over bytes already in memory, so they can be called (and fuzzed) without a
/// file. `name` is used only in error messages; `format` is the extension with or without its dot,
/// any case ("ply", ".PLY"): xyz, node, off, ply.
PointSet read_points_from_buffer(std::string_view name, std::string_view bytes, std::string_view format);

/// Writes `.xyz` points (one point a line, full precision, round-trips exactly).
void write_points(const std::filesystem::path& file, const PointSet& points);

}  // namespace molar::io
