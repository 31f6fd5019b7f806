#pragma once
/// \file tets.hpp
/// The canonical tetrahedra file `.tets` (DESIGN.md): one line per tetrahedron, its four vertex
/// indices ascending, lines sorted, no header. Two triangulations are identical exactly when their
/// `.tets` files are byte-identical.
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "molar/io/error.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::io {

using triangulation::Tet;

/// The canonical form: each tetrahedron's indices ascending, lines sorted.
std::vector<Tet> canonical_tets(std::vector<Tet> tets);
std::string canonical_tets_text(const std::vector<Tet>& tets);

/// Reads a `.tets` file (any sorting accepted; indices checked against `vertex_count` when given).
std::vector<Tet> read_tets(const std::filesystem::path& file, std::size_t vertex_count = 0);

/// `.tets` content already in memory; `name` is used only in error messages.
std::vector<Tet> read_tets_from_buffer(std::string_view name, std::string_view bytes,
                                       std::size_t vertex_count = 0);

}  // namespace molar::io
